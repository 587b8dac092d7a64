"""examples/workbench.ipynb executed headless (nbclient, an ipykernel of this interpreter), its
key numbers equal to the command line's for the same cases."""

import json
import os
import sys

import numpy as np
import pytest

TOP = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
NOTEBOOK = os.path.join(TOP, "examples", "workbench.ipynb")


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    pytest.importorskip("ipykernel")
    pytest.importorskip("matplotlib")
    work = tmp_path_factory.mktemp("notebook")
    # The kernel is this interpreter (its amcd: the build's through PYTHONPATH, or the installed
    # one), whatever kernels the machine has: a kernel spec of its own, first on JUPYTER_PATH.
    spec = work / "jupyter" / "kernels" / "amcd-test"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "amcd test", "language": "python"}))
    env = {"JUPYTER_PATH": str(work / "jupyter"), "PYDEVD_DISABLE_FILE_VALIDATION": "1"}
    if os.environ.get("PYTHONPATH"):  # the kernel runs in `work`: the paths made absolute
        env["PYTHONPATH"] = os.pathsep.join(os.path.abspath(p) for p in os.environ["PYTHONPATH"].split(os.pathsep))
    saved = {k: os.environ.get(k) for k in env}
    os.environ.update(env)
    try:
        nb = nbformat.read(NOTEBOOK, as_version=4)
        client = nbclient.NotebookClient(nb, timeout=300, kernel_name="amcd-test",
                                         resources={"metadata": {"path": str(work)}})
        client.execute()
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return nb, work


def summary_of(nb):
    cell = [c for c in nb.cells if "summary" in c.metadata.get("tags", [])][0]
    text = "".join(o["text"] for o in cell.outputs if o.get("name") == "stdout")
    return json.loads(text)


def test_every_cell_ran_and_drew(executed):
    nb, _ = executed
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert all(c.execution_count for c in code)
    assert not [o for c in code for o in c.outputs if o["output_type"] == "error"]
    pictures = sum(1 for c in code for o in c.outputs if "image/png" in o.get("data", {}))
    assert pictures >= 7  # spin-up, sensitivity, Bode, Campbell, tuned spin-up, fit, histogram


def test_numbers_equal_the_cli(executed, run_cli, tmp_path):
    nb, work = executed
    s = summary_of(nb)
    from conftest import read_csv

    run_cli("simulate", "--csv", tmp_path / "listing.csv", check_status=0)
    header, rows = read_csv(tmp_path / "listing.csv")
    gppp = np.array([float(r[header.index("GPPP")]) for r in rows])
    rpm = np.array([float(r[header.index("RPM")]) for r in rows])
    assert s["spinup_peak_gppp_in"] == gppp.max() and s["spinup_peak_rpm"] == rpm[gppp.argmax()]

    run_cli("linearize", "--rpm", 500, "--json", tmp_path / "lin.json", check_status=0)
    lin = json.loads((tmp_path / "lin.json").read_text())
    assert s["peak_sensitivity_axial_a"] == lin["sensitivity"]["sampled"][0]["peak_sensitivity"]

    run_cli("campbell", "--rpm-min", 0, "--rpm-max", 3000, "--rpm-step", 25, "--json", tmp_path / "cam.json",
            check_status=0)
    cam = json.loads((tmp_path / "cam.json").read_text())
    assert s["first_unstable_rpm"] == cam["first_unstable_rpm"]
    assert s["critical_speeds_rpm"] == [c["rpm"] for c in cam["critical_speeds"]] and s["critical_speeds_rpm"]

    run_cli("tune", "--rpm-final", 600, "--tune", "kaa,kar", "--objective", "gprms", "--max-evaluations", 12,
            "--threads", 1, "--json", tmp_path / "tune.json", check_status=0)
    assert s["tuned"] == json.loads((tmp_path / "tune.json").read_text())["tuned"]

    run_cli("fit-warp", "--data", work / "lab.csv", "--fit", "axial", "--threads", 1, "--json", tmp_path / "fit.json",
            check_status=0)
    assert s["fit_axial_warp_in"] == json.loads((tmp_path / "fit.json").read_text())["axial_warp"]
    assert abs(s["fit_axial_warp_in"] - 0.004) < 1e-4  # the lab rim's warp, recovered

    case = s["monte_carlo_case_0"]
    run_cli("simulate", *[x for k, v in case.items() for x in ("--" + k.replace("_", "-"), repr(v))],
            "--csv", tmp_path / "mc0.csv", check_status=0)
    header, rows = read_csv(tmp_path / "mc0.csv")
    assert s["monte_carlo_peak_gppp_in"][0] == max(float(r[header.index("GPPP")]) for r in rows)
    assert len(set(s["monte_carlo_peak_gppp_in"])) == len(s["monte_carlo_peak_gppp_in"])
