"""amcd.simulate against `amcd simulate`: the same tables, bit for bit as printed."""

import numpy as np
import pytest

import amcd
from conftest import format_number, read_csv

SHORT = dict(rpm_final=100, dt=0.002)


def assert_table_equals_csv(table, path):
    header, rows = read_csv(path)
    assert list(table.keys()) == header
    assert rows, "the CLI wrote no rows"
    for name, column in table.items():
        assert isinstance(column, np.ndarray) and column.ndim == 1
        assert len(column) == len(rows), name
    for i, row in enumerate(rows):
        for j, name in enumerate(header):
            value = table[name][i]
            mine = str(int(value)) if np.issubdtype(table[name].dtype, np.integer) else format_number(value)
            assert mine == row[j], f"row {i} column {name}: {mine} != {row[j]}"


def test_default_case_intervals_equal_cli_csv(run_cli, tmp_path):
    out = tmp_path / "default.csv"
    run_cli("simulate", "--report", "none", "--csv", out, check_status=0)
    r = amcd.simulate(amcd.Case())
    assert r.status == "completed"
    assert not r.history
    assert_table_equals_csv(r.intervals, out)
    # The columns are the shared table's names, with units.
    assert [c[0] for c in amcd.interval_columns()] == list(r.intervals.keys())
    assert r.intervals["NP"].dtype == np.int64
    assert r.samples == int(r.intervals["NP"].sum())


def test_history_equals_cli_history(run_cli, tmp_path):
    out, csv_out = tmp_path / "history.csv", tmp_path / "intervals.csv"
    run_cli("simulate", "--report", "none", "--rpm-final", 100, "--dt", 0.002, "--integrator", "rk4",
            "--history", out, "--history-every", 7, "--csv", csv_out, check_status=0)
    r = amcd.simulate(amcd.Case(integrator="rk4", **SHORT), history_every=7)
    assert r.status == "completed"
    assert [c[0] for c in amcd.history_columns()] == list(r.history.keys())
    assert_table_equals_csv(r.history, out)
    assert_table_equals_csv(r.intervals, csv_out)
    # Every 7th sample, the first included.
    assert len(r.history["TIME"]) == (r.samples + 6) // 7


def test_case_attributes_change_the_run(run_cli, tmp_path):
    case = amcd.Case(**SHORT)
    case.kar = 30.0
    case.axial_warp = 0.004
    out = tmp_path / "changed.csv"
    run_cli("simulate", "--report", "none", "--rpm-final", 100, "--dt", 0.002, "--kar", 30, "--axial-warp", 0.004,
            "--csv", out, check_status=0)
    r = amcd.simulate(case)
    assert_table_equals_csv(r.intervals, out)
    baseline = amcd.simulate(amcd.Case(**SHORT))
    assert not np.array_equal(baseline.intervals["GPPP"], r.intervals["GPPP"])


def test_touchdown_status_and_partial_row(run_cli, tmp_path):
    # No position feedback: the magnets' negative stiffness pulls the rim onto a pole face.
    case = amcd.Case(kaa=0, kar=0, **SHORT)
    out = tmp_path / "touchdown.csv"
    cli = run_cli("simulate", "--report", "none", "--rpm-final", 100, "--dt", 0.002, "--kaa", 0, "--kar", 0,
                  "--csv", out)
    assert cli.returncode == 3
    r = amcd.simulate(case)
    assert r.status == "touchdown"
    assert r.last_row_partial
    assert r.touchdown["station"] in ("A", "B", "C")
    assert abs(r.touchdown["gap_in"]) >= case.touchdown_gap * (1 - 1e-12)
    assert r.touchdown["description"] in cli.stderr
    assert_table_equals_csv(r.intervals, out)


def test_status_is_one_of_three(tmp_path):
    for case in (amcd.Case(**SHORT), amcd.Case(kaa=0, kar=0, **SHORT)):
        assert amcd.simulate(case).status in ("completed", "touchdown", "diverged")


def test_bad_history_every_and_invalid_case_raise_value_error():
    with pytest.raises(ValueError, match="history_every"):
        amcd.simulate(amcd.Case(**SHORT), history_every=-1)
    case = amcd.Case(**SHORT)
    case.print_interval = 1e-4  # shorter than dt: the simulator's own check, thrown on its thread
    assert "print-interval" in case.validate()
    with pytest.raises(ValueError, match="print-interval"):
        amcd.simulate(case)
    # No equilibrium (the magnets cannot hold a rim this heavy): EquilibriumError -> ValueError.
    with pytest.raises(ValueError, match="equilibrium"):
        amcd.simulate(amcd.Case(mass=1e6, **SHORT))
    # The module still works after failures on the worker thread.
    assert amcd.simulate(amcd.Case(**SHORT)).status == "completed"


def test_simulate_batch_equals_simulate_case_by_case():
    cases = [amcd.Case(kaa=k, trig=t, **SHORT) for k in (5000, 6000, 7000) for t in ("library", "polynomial")]
    cases.append(amcd.Case(kaa=0, kar=0, **SHORT))  # a touchdown beside them
    results = amcd.simulate_batch(cases, batch=4, threads=2)
    assert len(results) == len(cases)
    for case, r in zip(cases, results):
        one = amcd.simulate(case)
        assert r.status == one.status
        assert r.samples == one.samples
        for column, values in one.intervals.items():
            assert np.array_equal(r.intervals[column], values), column  # bit for bit
    assert results[-1].status == "touchdown"
    with pytest.raises(ValueError, match="case 1: .*print-interval"):
        bad = amcd.Case(**SHORT)
        bad.print_interval = 1e-4
        amcd.simulate_batch([amcd.Case(**SHORT), bad])
    with pytest.raises(ValueError, match="case 0: .*equilibrium"):
        amcd.simulate_batch([amcd.Case(mass=1e6, **SHORT)])
    with pytest.raises(ValueError, match="batch"):
        amcd.simulate_batch(cases, batch=3)
    assert amcd.simulate_batch([]) == []
