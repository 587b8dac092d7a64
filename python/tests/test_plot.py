"""amcd.plot: each picture from its analysis, saved to PNG, with units on the axes and named
curves; matplotlib only imported when a plot function runs. AMCD_PLOT_DIR (if set) keeps the
PNGs (experiments/python/ holds the checked ones)."""

import os
import subprocess
import sys

import numpy as np
import pytest

import amcd

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402


@pytest.fixture
def png(tmp_path):
    keep = os.environ.get("AMCD_PLOT_DIR")

    def save(fig, name):
        path = os.path.join(keep or str(tmp_path), name)
        fig.savefig(path, dpi=60)
        with open(path, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"
        matplotlib.pyplot.close(fig)
        return path

    return save


def legend_texts(ax):
    legend = ax.get_legend()
    return [t.get_text() for t in legend.get_texts()] if legend else []


def test_import_amcd_does_not_import_matplotlib():
    code = "import sys, amcd, amcd.plot; print('matplotlib' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False"


@pytest.fixture(scope="module")
def cam():
    return amcd.campbell(amcd.Case(dt=0.002), rpm_min=0, rpm_max=3000, rpm_step=25)


def test_campbell(cam, png):
    fig, axes = amcd.plot.campbell(cam)
    assert isinstance(fig, Figure) and axes.shape == (2, 3)
    assert "(Hz)" in axes[0, 0].get_ylabel() and "rev/min" in axes[1, 0].get_xlabel()
    assert "damping ratio" in axes[1, 2].get_ylabel()
    names = legend_texts(axes[1, 1])  # the key below the panels
    assert any(n.endswith("forward whirl") for n in names) and any(n.endswith("backward whirl") for n in names)
    assert "2X (axial warp (WAL))" in names and "crossing (critical speed)" in names
    assert axes[0, 1].get_title() == "sampled (ZOH plant, listing PD)"
    assert axes[1, 0].get_ylim() == axes[1, 2].get_ylim()  # one damping scale
    # The crossings drawn are the result's critical speeds.
    crossings = [c for c in cam["critical_speeds"] if c["kind"] == "crossing" and c["model"] == "sampled"]
    marks = [line for line in axes[0, 1].get_lines() if line.get_label() == "crossing (critical speed)"][0]
    assert np.allclose(marks.get_xdata(), [c["rpm"] for c in crossings])
    png(fig, "campbell.png")
    fig, axes = amcd.plot.campbell(cam, models=["sampled"])
    assert axes.shape == (2, 1)
    png(fig, "campbell_sampled.png")
    with pytest.raises(ValueError, match="model"):
        amcd.plot.campbell(cam, models=["analog"])
    with pytest.raises(TypeError, match="result"):
        amcd.plot.campbell([1, 2])
    with pytest.raises(ValueError, match="result"):
        amcd.plot.campbell({"table": {}})


@pytest.fixture(scope="module")
def lin():
    return amcd.linearize(amcd.Case(), rpm=500, points=400)


def test_bode_nyquist_sensitivity(lin, png):
    fig, axes = amcd.plot.bode(lin)
    assert axes[0].get_ylabel() == "|L| (dB)" and axes[1].get_ylabel() == "arg L (deg)"
    assert axes[1].get_xlabel() == "frequency (Hz)" and axes[0].get_xscale() == "log"
    assert legend_texts(axes[0]) == ["axial A", "axial B", "axial C", "radial A", "radial B", "radial C"]
    png(fig, "bode.png")
    fig, ax = amcd.plot.nyquist(lin, loops=["axial A", "radial A"])
    assert ax.get_xlabel() == "Re L (1)"
    assert "ISO 14839-3 B/C: |S| = %g" % lin["sensitivity"]["iso_14839_3_zone_limits"]["bc"] in legend_texts(ax)
    png(fig, "nyquist.png")
    fig, ax = amcd.plot.sensitivity(lin, model="continuous")
    texts = legend_texts(ax)
    zones = lin["sensitivity"]["iso_14839_3_zone_limits"]
    for name, key in (("A/B", "ab"), ("B/C", "bc"), ("C/D", "cd")):
        line = [l for l in ax.get_lines() if l.get_label().startswith("ISO 14839-3 " + name)][0]
        assert np.allclose(line.get_ydata(), 20 * np.log10(zones[key]))
    peak = lin["sensitivity"]["continuous"][0]
    assert any(t.startswith("axial A: peak %.2f" % peak["peak_sensitivity"]) and t.endswith("zone " + peak["iso_zone"])
               for t in texts)
    assert ax.get_ylabel() == "|S| (dB)"
    png(fig, "sensitivity.png")
    with pytest.raises(ValueError, match="loops"):
        amcd.plot.bode(lin, loops=["axial D"])
    with pytest.raises(ValueError, match="model"):
        amcd.plot.sensitivity(lin, model="simulation")


def test_spinup(png):
    case = amcd.Case(rpm_final=1000.0)
    result = amcd.simulate(case)
    fig, axes = amcd.plot.spinup(result, crlim=case.crlim)
    assert axes[0].get_ylabel() == "station A axial gap (in)" and axes[2].get_ylabel() == "supply current (A)"
    assert axes[1].get_ylabel() == "gap peak to peak (in)"
    assert legend_texts(axes[0]) == ["GPPP, peak to peak", "GPRMS"]
    assert legend_texts(axes[1]) == ["%s gap, station %s" % (a, s) for a in ("axial", "radial") for s in "ABC"]
    assert "CRLIM %g A, the supply limit" % case.crlim in legend_texts(axes[2])
    gppp = axes[0].get_lines()[0]
    assert np.array_equal(gppp.get_ydata(), result.intervals["GPPP"])
    radial_c = axes[1].get_lines()[5]
    assert np.array_equal(radial_c.get_ydata(), result.intervals["gap.radial.C.pp"])
    png(fig, "spinup.png")
    with pytest.raises(TypeError, match="result"):
        amcd.plot.spinup({"RPM": []})


def test_fit(run_cli, tmp_path, png):
    data = tmp_path / "lab.csv"
    short = ["--rpm-final", 1000, "--dt", 0.002]
    run_cli("synth-data", *short, "--axial-warp", 0.004, "--noise", 2e-5, "--out", data, check_status=0)
    result = amcd.fit_warp(amcd.Case(rpm_final=1000, dt=0.002), data=[str(data)], fit=["axial"], threads=1)
    series = result["runs"][0]["series"]
    assert isinstance(series, amcd.Table)
    for col in result["runs"][0]["columns"]:
        assert np.allclose(series[col + "_residual"], series[col + "_fitted"] - series[col], equal_nan=True)
    fig, axes = amcd.plot.fit(result)
    assert axes.shape == (2, len(result["runs"][0]["columns"]))
    first = result["runs"][0]["columns"][0]
    assert legend_texts(axes[0, 0]) == [first + " measured", first + " fitted"]
    assert axes[0, 0].get_ylabel().endswith("(in)") or axes[0, 0].get_ylabel().endswith("(A)")
    assert "axial_warp" in fig._suptitle.get_text()
    png(fig, "fit.png")
    with pytest.raises(ValueError, match="run"):
        amcd.plot.fit(result, run=3)


def test_pareto_of_a_synthetic_design_table(png):
    rng = np.random.default_rng(7)
    n = 60
    structure = np.array(["pd", "pd+notch", "pid+synchronous"])[rng.integers(0, 3, n)]
    gppp = rng.uniform(1e-3, 2e-2, n)
    peak = 1.2 + 0.02 / gppp * rng.uniform(0.5, 1.5, n)
    design = {"gppp_in": gppp, "peak_sensitivity": peak, "structure": structure, "kaa": rng.uniform(4e3, 9e3, n)}
    fig, ax = amcd.plot.pareto(design)
    assert ax.get_xlabel() == "gppp_in (in)" and ax.get_ylabel() == "peak_sensitivity (1)"
    front = [l for l in ax.get_lines() if l.get_label() == "Pareto front (all structures)"][0]
    fx, fy = front.get_xdata(), front.get_ydata()
    # Every front point is dominated by no candidate, and every other candidate by a front point.
    for x, y in zip(fx, fy):
        assert not np.any((gppp <= x) & (peak <= y) & ((gppp < x) | (peak < y)))
    for x, y in zip(gppp, peak):
        assert np.any((fx <= x) & (fy <= y))
    assert "pd+notch front" in legend_texts(ax)
    png(fig, "pareto.png")
    pandas = pytest.importorskip("pandas")
    fig, ax = amcd.plot.pareto(pandas.DataFrame(design), objectives=("peak_sensitivity", "gppp_in"))
    assert ax.get_xlabel() == "peak_sensitivity (1)"
    matplotlib.pyplot.close(fig)
    with pytest.raises(ValueError, match="objectives"):
        amcd.plot.pareto(design, objectives=("gppp_in", "nothing"))
    with pytest.raises(TypeError, match="design"):
        amcd.plot.pareto([1, 2, 3])
