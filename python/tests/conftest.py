"""Shared fixtures: the amcd executable the module is compared with (AMCD_BINARY, set by ctest)."""

import csv
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def amcd_binary():
    path = os.environ.get("AMCD_BINARY")
    if not path or not os.path.exists(path):
        pytest.fail("AMCD_BINARY must name the amcd executable (ctest sets it)")
    return path


@pytest.fixture
def run_cli(amcd_binary):
    """Runs `amcd ARGS...`; returns the CompletedProcess (stdout, stderr as text)."""

    def run(*args, check_status=None):
        done = subprocess.run([amcd_binary, *map(str, args)], capture_output=True, text=True)
        if check_status is not None:
            assert done.returncode == check_status, done.stderr
        return done

    return run


def read_csv(path):
    """(header, rows) of a CSV whose comment lines start with '#'; cells kept as text."""
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    rows = list(csv.reader(lines))
    return rows[0], rows[1:]


def format_number(value):
    """The CLI's number format: %.16E, with -0 printed as 0."""
    value = float(value)
    if value == 0.0:
        value = 0.0
    return "%.16E" % value
