"""The type stubs shipped with the module: they are what scripts/python_stubs.py writes from it,
and mypy accepts a typed script using amcd (examples/typed_example.py) and the stubs, and
rejects a wrong call."""

import os
import site
import subprocess
import sys

import pytest

import amcd

TOP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
PACKAGE = os.path.dirname(os.path.abspath(amcd.__file__))


def mypy(tmp_path, *args):
    pytest.importorskip("mypy")
    env = dict(os.environ)
    parent = os.path.dirname(PACKAGE)
    if parent not in site.getsitepackages():  # the build tree's package; an installed one mypy finds itself
        env["MYPYPATH"] = parent
    command = [sys.executable, "-m", "mypy", "--python-executable", sys.executable, "--cache-dir",
               str(tmp_path / "mypy-cache"), "--no-error-summary", "--hide-error-context", *args]
    return subprocess.run(command, capture_output=True, text=True, env=env, cwd=str(tmp_path))


def test_the_stubs_are_the_module_s():
    stubs = os.path.join(PACKAGE, "__init__.pyi")
    done = subprocess.run([sys.executable, os.path.join(TOP, "scripts", "python_stubs.py"), "--check", stubs],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    text = open(stubs, encoding="utf-8").read()
    assert "def simulate(case: Case, history_every: int = ...) -> SimulationResult: ..." in text
    assert "class Table(dict[str, Any]):" in text


def test_mypy_accepts_the_typed_example_and_the_stubs(tmp_path):
    done = mypy(tmp_path, "--strict", os.path.join(PACKAGE, "__init__.pyi"))
    assert done.returncode == 0, done.stdout + done.stderr
    done = mypy(tmp_path, "--disallow-untyped-defs", os.path.join(TOP, "examples", "typed_example.py"))
    assert done.returncode == 0, done.stdout + done.stderr


def test_mypy_rejects_a_wrong_call(tmp_path):
    script = tmp_path / "wrong.py"
    script.write_text("import amcd\n\nr = amcd.simulate('case.toml')\ns: int = r.status\n")
    done = mypy(tmp_path, str(script))
    assert done.returncode == 1
    assert 'Argument 1 to "simulate" has incompatible type "str"; expected "Case"' in done.stdout, done.stdout
    assert 'Incompatible types in assignment (expression has type "str", variable has type "int")' in done.stdout
