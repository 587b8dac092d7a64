"""Tables: the Campbell eigenvalue table against `amcd campbell --csv`, SimulationResult.to_pandas
against `amcd simulate --csv`, and amcd's CSVs (leading '#' comment lines) read by numpy and
pandas in the one line docs/python.md gives for each."""

import numpy as np
import pytest

import amcd


def read_numpy(path):
    # docs/python.md's numpy line: comment lines dropped, the header names the fields.
    return np.genfromtxt((l for l in open(path) if not l.startswith("#")), delimiter=",", names=True, dtype=None, encoding="utf-8", deletechars="")


def read_pandas(pd, path):
    # docs/python.md's pandas line: round_trip reads the %.16E numbers back exactly.
    return pd.read_csv(path, comment="#", float_precision="round_trip")


def test_campbell_table_is_the_cli_csv(run_cli, tmp_path):
    out = tmp_path / "campbell.csv"
    run_cli("campbell", "--dt", 0.002, "--rpm-min", 0, "--rpm-max", 1000, "--rpm-step", 100, "--csv", out, check_status=0)
    cli = read_numpy(out)
    table = amcd.campbell(amcd.Case(dt=0.002), rpm_min=0, rpm_max=1000, rpm_step=100)["table"]
    assert isinstance(table, amcd.Table)
    assert list(table) == list(cli.dtype.names)
    assert all(len(column) == len(cli) for column in table.values())
    for name in table:
        mine, theirs = table[name], cli[name]
        if mine.dtype.kind == "U":
            assert mine.tolist() == theirs.tolist(), name
        else:  # the CSV's %.16E numbers read back exactly; empty z cells are NaN
            assert np.array_equal(mine, theirs.astype(mine.dtype), equal_nan=mine.dtype.kind == "f"), name
    assert set(table["model"]) == {"continuous", "sampled", "simulation"}
    assert np.isnan(table["z_abs"][table["model"] == "continuous"]).all()
    assert not np.isnan(table["z_abs"][table["model"] == "sampled"]).any()


def test_tables_to_pandas_equal_the_csvs(run_cli, tmp_path):
    pandas = pytest.importorskip("pandas")
    out = tmp_path / "campbell.csv"
    run_cli("campbell", "--rpm-min", 0, "--rpm-max", 200, "--rpm-step", 100, "--csv", out, check_status=0)
    cli = read_pandas(pandas, out)
    frame = amcd.campbell(amcd.Case(), rpm_min=0, rpm_max=200, rpm_step=100)["table"].to_pandas()
    assert list(frame.columns) == list(cli.columns) and len(frame) == len(cli)
    pandas.testing.assert_frame_equal(frame, cli, check_dtype=False, check_exact=True)

    sim = tmp_path / "run.csv"
    hist = tmp_path / "history.csv"
    run_cli("simulate", "--rpm-final", 100, "--csv", sim, "--history", hist, "--history-every", 1000, check_status=0)
    result = amcd.simulate(amcd.Case(rpm_final=100), history_every=1000)
    pandas.testing.assert_frame_equal(result.to_pandas(), read_pandas(pandas, sim), check_dtype=False,
                                      check_exact=True)
    history = result.to_pandas("history")
    assert list(history.columns) == [c[0] for c in amcd.history_columns()]
    pandas.testing.assert_frame_equal(history, read_pandas(pandas, hist), check_dtype=False, check_exact=True)
    with pytest.raises(ValueError, match="table"):
        result.to_pandas("nothing")


def test_simulate_csv_with_numpy(run_cli, tmp_path):
    sim = tmp_path / "run.csv"
    run_cli("simulate", "--rpm-final", 100, "--csv", sim, check_status=0)
    rows = read_numpy(sim)
    result = amcd.simulate(amcd.Case(rpm_final=100))
    assert list(rows.dtype.names) == list(result.intervals)
    for name, column in result.intervals.items():
        assert np.array_equal(rows[name], column), name
