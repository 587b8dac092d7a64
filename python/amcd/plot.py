"""Pictures of amcd's results with matplotlib (imported only when a function here is called).

    import amcd, amcd.plot
    fig, axes = amcd.plot.campbell(amcd.campbell(amcd.Case(), rpm_max=3000, rpm_step=10))
    fig.savefig("campbell.png")

Each function takes what the amcd function of the same subject returns and gives back
(figure, axes): a matplotlib Figure and its Axes (a 2-D numpy array of them where there are
several panels). Axes carry their units, legends name the curves. Nothing is shown or saved:
call fig.savefig(...) or plt.show().
"""

from __future__ import annotations

import math
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

__all__ = ["campbell", "bode", "nyquist", "sensitivity", "spinup", "fit", "pareto"]

MODELS = ("continuous", "sampled", "simulation")
# Line colours by whirl, cycled per panel (as `amcd campbell --plot` draws them).
_FORWARD = ("#d62728", "#ff7f0e", "#e377c2", "#8c1a1a")
_BACKWARD = ("#1f77b4", "#17becf", "#393b79", "#6baed6")
_NO_WHIRL = ("#2ca02c", "#8c564b", "#bcbd22", "#7f7f7f")
_LOOPS = ("axial A", "axial B", "axial C", "radial A", "radial B", "radial C")
_LOOP_COLOURS = ("#d62728", "#ff7f0e", "#8c564b", "#1f77b4", "#17becf", "#2ca02c")
# ISO 14839-3 zone boundaries of the peak sensitivity, colours as the CLI's pictures.
_ZONES = (("ab", "A/B", "#2ca02c"), ("bc", "B/C", "#bcbd22"), ("cd", "C/D", "#7f0000"))


def _pyplot() -> Any:
    try:
        import matplotlib  # type: ignore[import]  # (3.6 ships no type information)
        import matplotlib.pyplot as plt  # type: ignore[import]
    except ImportError as error:  # an optional dependency
        raise ImportError("amcd.plot needs matplotlib (Debian: python3-matplotlib)") from error
    del matplotlib
    return plt


def _need(value: Any, keys: Sequence[str], argument: str, what: str) -> None:
    if not isinstance(value, Mapping):
        raise TypeError("%s: must be %s (a dict; given %s)" % (argument, what, type(value).__name__))
    missing = [k for k in keys if k not in value]
    if missing:
        raise ValueError("%s: not %s (no %s)" % (argument, what, ", ".join(repr(k) for k in missing)))


def _model_argument(model: str, choices: Sequence[str]) -> str:
    if model not in choices:
        raise ValueError("model: must be one of %s (given %r)" % (", ".join(choices), model))
    return model


# ------------------------------------------------------------------ Campbell


def _mode_lines(table: Mapping[str, Any], model: str, rpm_step: float) -> Dict[int, Tuple[Any, Any, Any]]:
    """{mode id: (rpm, frequency_hz, damping_ratio)} of the drawn lines of one model: complex
    poles in the upper half plane, not memory modes or overdamped ones (damping >= 0.99); a
    line breaks (NaN) where it skips more than 1.5 sweep steps."""
    rows = table["model"] == model
    discrete = model != "continuous"
    imag = table["z_imag"] if discrete else table["s_imag"]
    memory = np.char.find(table["label"].astype(str), "memory") >= 0
    keep = rows & ~memory & (imag != 0.0) & (table["damping_ratio"] < 0.99) & (table["s_imag"] > 0.0)
    lines: Dict[int, Tuple[Any, Any, Any]] = {}
    for mode in np.unique(table["mode"][keep]):
        pick = keep & (table["mode"] == mode)
        rpm, f, d = table["rpm"][pick], table["frequency_hz"][pick], table["damping_ratio"][pick]
        order = np.argsort(rpm, kind="stable")
        rpm, f, d = rpm[order], f[order], d[order]
        gaps = np.nonzero(np.diff(rpm) > 1.5 * rpm_step)[0] + 1
        broken = [np.insert(np.asarray(a, float), gaps, np.nan) for a in (rpm, f, d)]
        lines[int(mode)] = (broken[0], broken[1], broken[2])
    return lines


def _campbell_panels(axes: Any, result: Mapping[str, Any], model: str, column: int) -> float:
    """Draws one model's two panels; returns the highest mode frequency drawn, Hz."""
    top, bottom = axes[0, column], axes[1, column]
    table = result["table"]
    tracks = {t["id"]: t for t in result["modes"][model]}
    lines = _mode_lines(table, model, float(result["rpm_step"]))
    counts = {"forward": 0, "backward": 0, "none": 0}
    seen: Dict[str, int] = {}
    every = max(1, len(np.unique(table["rpm"])) // 12)
    f_max = 0.0
    for mode, (rpm, f, d) in lines.items():
        track = tracks.get(mode, {"name": "mode %d" % mode, "whirl": "none"})
        whirl = track["whirl"] if track["whirl"] in counts else "none"
        palette = {"forward": _FORWARD, "backward": _BACKWARD, "none": _NO_WHIRL}[whirl]
        colour = palette[counts[whirl] % 4]
        counts[whirl] += 1
        seen[track["name"]] = seen.get(track["name"], 0) + 1
        name = track["name"] + (" #%d" % seen[track["name"]] if seen[track["name"]] > 1 else "")
        name += ", no whirl" if whirl == "none" else ", %s whirl" % whirl
        style = dict(color=colour, lw=2.5 if whirl == "forward" else 1.3, markevery=every, ms=5,
                     marker={"forward": "^", "backward": "v", "none": "o"}[whirl], label=name)
        top.plot(rpm, f, **style)
        bottom.plot(rpm, d, **style)
        f_max = max(f_max, float(np.nanmax(f, initial=0.0)))
    _campbell_marks(top, bottom, result, model)
    return f_max


def _campbell_marks(top: Any, bottom: Any, result: Mapping[str, Any], model: str) -> None:
    """n x rev lines, peak responses and crossings (critical speeds) on a model's two panels."""
    rpm = np.linspace(float(result["rpm_min"]), float(result["rpm_max"]), 200)
    for e in result["excitation_orders"]:
        top.plot(rpm, rpm * e["order"] / 60.0, ls="--", lw=1.1, color="#777777",
                 label="%dX (%s)" % (e["order"], e["source"]))
    crossings = [c for c in result["critical_speeds"] if c["kind"] == "crossing" and c["model"] == model]
    if crossings:
        for ax, key in ((top, "frequency_hz"), (bottom, "damping")):
            ax.plot([c["rpm"] for c in crossings], [c[key] for c in crossings], "o", ms=10, mfc="none", mew=2,
                    color="black", label="crossing (critical speed)")
    for c in result["critical_speeds"]:
        if c["kind"] != "peak_response" or c["model"] != model:
            continue
        colour = "#9467bd" if c["order"] == 2 else "#bc80bd"
        for ax in (top, bottom):
            ax.axvline(c["rpm"], ls=":", lw=1, color=colour)
        if c["gap"] in ("GAA", "GRA"):
            top.annotate("%dX peak %s %.0f rpm" % (c["order"], c["gap"], c["rpm"]), (c["rpm"], 0.98 if c["order"] == 2 else 0.6),
                         xycoords=("data", "axes fraction"), rotation=90, ha="right", va="top", fontsize=8, color="#6a3d9a")


def campbell(result: Mapping[str, Any], models: Sequence[str] = MODELS) -> Tuple[Any, Any]:
    """The Campbell diagram of an amcd.campbell(...) result, as `amcd campbell --plot` draws it.

    Per model (columns; the three by default) the damped natural frequency |Im s|/2 pi (Hz,
    top) and the damping ratio -Re s/|s| (bottom, the unstable half shaded) of each tracked
    mode versus the spin rate (rev/min), coloured by whirl (forward: reds, thick, triangles up;
    backward: blues, triangles down; no whirl: greens), the excitation lines n x rev
    (f = n rpm / 60, grey dashes), the crossings of the two (critical speeds, black circles)
    and the warp responses' peaks (purple dotted verticals).

    Returns (figure, axes), axes of shape (2, len(models)).
    """
    _need(result, ("table", "modes", "critical_speeds", "excitation_orders", "rpm_min", "rpm_max", "rpm_step"),
          "result", "an amcd.campbell result")
    for m in models:
        _model_argument(m, MODELS)
    plt = _pyplot()
    fig, axes = plt.subplots(2, len(models), figsize=(max(6 * len(models), 8), 11), sharex=True, squeeze=False,
                             constrained_layout=True)
    f_max = 1.0
    for column, model in enumerate(models):
        f_max = max(f_max, _campbell_panels(axes, result, model, column))
    lows, highs = zip(*(axes[1, column].get_ylim() for column in range(len(models))))
    low, high = min(min(lows), -0.05), max(highs)  # one damping scale for every model
    x_min = float(result["rpm_min"])
    x_max = max(float(result["rpm_max"]), x_min + 1.0)
    titles = _CAMPBELL_BLOCK_TITLES if result.get("controller_blocks") else _CAMPBELL_TITLES
    for column, model in enumerate(models):
        top, bottom = axes[0, column], axes[1, column]
        top.set_title(titles[model])
        top.set_ylim(0.0, 1.1 * f_max)
        top.set_ylabel("damped natural frequency |Im s|/2$\\pi$ (Hz)")
        for e in result["excitation_orders"]:  # "nX" where the line leaves the panel
            x_end = min(x_max, 1.1 * f_max * 60.0 / e["order"])
            top.text(0.97 * x_end, 0.97 * x_end * e["order"] / 60.0, " %dX" % e["order"], color="#555555",
                     ha="left", va="center", fontsize=8)
        bottom.axhspan(low, 0.0, color="#ffdddd", zorder=0)
        bottom.axhline(0.0, color="#aa0000", lw=1)
        bottom.set_ylim(low, high)
        bottom.set_title(titles[model])
        bottom.set_ylabel("damping ratio $-$Re s/|s| (unstable below 0)")
        bottom.set_xlabel("spin rate (rev/min)")
        bottom.set_xlim(x_min, x_max)
        for ax in (top, bottom):
            ax.grid(True, alpha=0.4)
        # The key below the panels (as the CLI's): the modes, the n x rev lines, the crossings.
        handles, labels = top.get_legend_handles_labels()
        bottom.legend(handles, labels, fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
    fig.suptitle("Campbell diagram: damped natural frequencies and damping versus spin rate,%sdt %g s, %s x%d"
                 % ("\n" if len(models) < 3 else " ", result.get("dt_s", float("nan")), result.get("integrator", "?"),
                    result.get("substeps", 1)))
    return fig, axes


_CAMPBELL_TITLES = {"continuous": "continuous (ideal analog PD)", "sampled": "sampled (ZOH plant, listing PD)",
                    "simulation": "simulation (listing integrator at dt)"}
_CAMPBELL_BLOCK_TITLES = {"continuous": "continuous (analog prototypes of the blocks)",
                          "sampled": "sampled (ZOH plant, controller blocks)",
                          "simulation": "simulation (integrator and controller blocks at dt)"}


# ------------------------------------------------------------------ loops: Bode, Nyquist, |S|


def _loops(lin: Mapping[str, Any], model: str, loops: Optional[Sequence[str]]) -> List[Tuple[str, Any, Optional[str]]]:
    _need(lin, ("responses", "sensitivity"), "lin", "an amcd.linearize result")
    _model_argument(model, ("sampled", "continuous"))
    responses = lin["responses"][model]
    names = list(responses) if loops is None else list(loops)
    for name in names:
        if name not in responses:
            raise ValueError("loops: no loop %r (the loops: %s)" % (name, ", ".join(responses)))
    return [(name, responses[name], _LOOP_COLOURS[_LOOPS.index(name) % 6] if name in _LOOPS else None) for name in names]


def _title(lin: Mapping[str, Any], what: str, model: str) -> str:
    return "%s, %s model, %g rpm, dt %g s" % (what, model, lin.get("rpm", float("nan")), lin.get("dt_s", float("nan")))


def bode(lin: Mapping[str, Any], model: str = "sampled", loops: Optional[Sequence[str]] = None) -> Tuple[Any, Any]:
    """Bode plot of each station loop's gain L (the loop broken at its coil current, the others
    closed) from an amcd.linearize(...) result: |L| in dB (top) and arg L in degrees (bottom)
    versus frequency (Hz, log scale, 0.01 Hz to Nyquist), model "sampled" or "continuous",
    loops the names to draw ("axial A" .. "radial C"; default all six).

    Returns (figure, axes), axes of shape (2,).
    """
    chosen = _loops(lin, model, loops)
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for name, t, colour in chosen:
        axes[0].semilogx(t["frequency_hz"], 20.0 * np.log10(t["loop_gain"]), color=colour, label=name)
        axes[1].semilogx(t["frequency_hz"], t["loop_phase_deg"], color=colour, label=name)
    axes[0].axhline(0.0, color="black", lw=0.8)
    # The sampled loop's gain dives at the Nyquist frequency: the scale stops 100 dB under the top.
    gains = np.concatenate([20.0 * np.log10(t["loop_gain"]) for _, t, _ in chosen])
    top = float(np.nanmax(gains[np.isfinite(gains)], initial=0.0))
    axes[0].set_ylim(max(float(np.nanmin(gains[np.isfinite(gains)], initial=-100.0)), top - 100.0) - 5.0, top + 10.0)
    axes[0].set_ylabel("|L| (dB)")
    axes[1].set_ylabel("arg L (deg)")
    axes[1].set_yticks(np.arange(-180, 181, 90))
    axes[1].set_xlabel("frequency (Hz)")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.4)
        ax.legend(fontsize=8, ncol=2)
    fig.suptitle(_title(lin, "Loop gain L (Bode)", model))
    fig.tight_layout()
    return fig, axes


def _zone_limits(lin: Mapping[str, Any]) -> List[Tuple[float, str, str]]:
    z = lin["sensitivity"]["iso_14839_3_zone_limits"]
    return [(float(z[key]), name, colour) for key, name, colour in _ZONES]


def nyquist(lin: Mapping[str, Any], model: str = "sampled", loops: Optional[Sequence[str]] = None) -> Tuple[Any, Any]:
    """Nyquist plot of each station loop's gain L (Re L, Im L; frequencies 0.01 Hz to Nyquist,
    and their mirror images dotted) from an amcd.linearize(...) result, with the critical point
    -1 and the circles |1 + L| = 1/limit around it where the peak sensitivity |S| reaches the
    ISO 14839-3 zone boundaries A/B, B/C and C/D (a curve entering a circle enters that zone).

    Returns (figure, axes), one Axes.
    """
    chosen = _loops(lin, model, loops)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(10.5, 7.5))
    for name, t, colour in chosen:
        L = np.asarray(t["L"])
        ax.plot(L.real, L.imag, color=colour, label=name)
        ax.plot(L.real, -L.imag, color=colour, ls=":", lw=0.8)
    angle = np.linspace(0.0, 2.0 * np.pi, 361)
    for limit, name, colour in _zone_limits(lin):
        r = 1.0 / limit
        ax.plot(-1.0 + r * np.cos(angle), r * np.sin(angle), ls="--", lw=1.3, color=colour,
                label="ISO 14839-3 %s: |S| = %g" % (name, limit))
    ax.plot([-1.0], [0.0], "k+", ms=14, mew=2, label="critical point -1")
    ax.set_xlim(-3.0, 2.0)
    ax.set_ylim(-2.5, 2.5)
    ax.set_aspect("equal")
    ax.set_xlabel("Re L (1)")
    ax.set_ylabel("Im L (1)")
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ax.set_title(_title(lin, "Loop gain L (Nyquist)", model))
    fig.tight_layout()
    return fig, ax


def sensitivity(lin: Mapping[str, Any], model: str = "sampled", loops: Optional[Sequence[str]] = None) -> Tuple[Any, Any]:
    """Each station loop's sensitivity |S| = |1/(1 + L)| in dB versus frequency (Hz, log scale)
    from an amcd.linearize(...) result, with the ISO 14839-3 zone boundaries A/B, B/C and C/D
    of the peak |S| as horizontal lines (as `amcd linearize --sensitivity-plot` draws them),
    each loop's peak marked and its zone in the legend.

    Returns (figure, axes), one Axes.
    """
    chosen = _loops(lin, model, loops)
    peaks = {p["loop"]: p for p in lin["sensitivity"][model]}
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(10, 6))
    for name, t, colour in chosen:
        p = peaks.get(name)
        label = name if p is None else "%s: peak %.2f (%.1f dB) at %.1f Hz, zone %s" % (
            name, p["peak_sensitivity"], p["peak_sensitivity_db"], p["peak_frequency_hz"], p["iso_zone"])
        ax.semilogx(t["frequency_hz"], 20.0 * np.log10(t["sensitivity"]), color=colour, label=label)
        if p is not None and p["peak_frequency_hz"] > 0.0:
            ax.plot([p["peak_frequency_hz"]], [p["peak_sensitivity_db"]], "o", color=colour, mfc="none")
    for limit, name, colour in _zone_limits(lin):
        ax.axhline(20.0 * math.log10(limit), ls="--", lw=1.5, color=colour,
                   label="ISO 14839-3 %s: |S| = %g (%.1f dB)" % (name, limit, 20.0 * math.log10(limit)))
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|S| (dB)")
    ax.grid(True, which="both", alpha=0.4)
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title(_title(lin, "Sensitivity |S| = |1/(1+L)|", model))
    fig.tight_layout()
    return fig, ax


# ------------------------------------------------------------------ runs and fits


def spinup(result: Any, crlim: Optional[float] = None) -> Tuple[Any, Any]:
    """A spin-up of amcd.simulate(...): station A's axial gap peak to peak (GPPP) and RMS
    (GPRMS), in, versus the spin rate (top, as `amcd simulate --plot`); every station's axial
    and radial gap peak to peak (gap.axial.A.pp .. gap.radial.C.pp), in (middle); the supply
    current's mean (CRBAR) and largest (CRU), A (bottom), with the supply limit crlim (A, a
    case's crlim) if given; the touchdown's rpm marked when the run ended in one.

    Returns (figure, axes), axes of shape (3,).
    """
    intervals: Any = getattr(result, "intervals", None)
    _need(intervals, ("RPM", "GPPP", "GPRMS", "CRBAR", "CRU", "gap.radial.C.pp"), "result",
          "an amcd.SimulationResult")
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(9, 9.5), sharex=True)
    rpm = intervals["RPM"]
    axes[0].plot(rpm, intervals["GPPP"], lw=2, color="#c0392b", label="GPPP, peak to peak")
    axes[0].plot(rpm, intervals["GPRMS"], lw=2, color="#2c7fb8", label="GPRMS")
    axes[0].set_ylabel("station A axial gap (in)")
    colours = {"A": "#1b9e77", "B": "#d95f02", "C": "#7570b3"}
    for axis, style in (("axial", "-"), ("radial", "--")):
        for station, colour in colours.items():
            name = "gap.%s.%s.pp" % (axis, station)
            axes[1].plot(rpm, intervals[name], ls=style, lw=1.5, color=colour,
                         label="%s gap, station %s" % (axis, station))
    axes[1].set_ylabel("gap peak to peak (in)")
    axes[2].plot(rpm, intervals["CRBAR"], lw=2, color="#238b45", label="CRBAR, mean")
    axes[2].plot(rpm, intervals["CRU"], lw=1, color="#6a3d9a", label="CRU, largest")
    if crlim is not None:
        axes[2].axhline(float(crlim), ls="--", lw=2, color="red", label="CRLIM %g A, the supply limit" % crlim)
    axes[2].set_ylabel("supply current (A)")
    axes[2].set_xlabel("spin rate RPM (rev/min)")
    if result.status != "completed" and "rpm" in result.touchdown:
        for ax in axes:
            ax.axvline(result.touchdown["rpm"], color="black", ls=":", label="%s at %.0f rpm" % (result.status, result.touchdown["rpm"]))
    for ax in axes:
        ax.grid(True, alpha=0.4)
        ax.legend(fontsize=8, loc="best")
    fig.suptitle("Spin-up: %s, %d print intervals" % (result.status, len(rpm)))
    fig.tight_layout()
    return fig, axes


def fit(result: Mapping[str, Any], run: int = 0) -> Tuple[Any, Any]:
    """A warp fit of amcd.fit_warp(...): per fitted column of run `run` (panels side by side)
    the measured values (points) and the model at the estimate (line) versus the spin rate
    (rev/min; time, s, for a history), above their residuals fitted - measured; units in or A
    (CRBAR). The estimates (+- their standard deviations) are in the title.

    Returns (figure, axes), axes of shape (2, n_columns).
    """
    _need(result, ("runs", "start", "residual_rms"), "result", "an amcd.fit_warp result")
    if not isinstance(run, int) or not 0 <= run < len(result["runs"]):
        raise ValueError("run: must be an index 0..%d of result['runs'] (given %r)" % (len(result["runs"]) - 1, run))
    r = result["runs"][run]
    t = r["series"]
    columns = list(r["columns"])
    intervals = r["kind"] == "intervals"
    x = t["RPM"] if intervals else t["TIME"]
    rows = slice(1, None) if intervals else slice(None)  # an interval table's TIME = 0 row is not fitted
    plt = _pyplot()
    per_row = min(3, len(columns))
    rows_of_panels = (len(columns) + per_row - 1) // per_row
    fig, grid = plt.subplots(2 * rows_of_panels, per_row, figsize=(5.5 * per_row, 5 * rows_of_panels), squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1] * rows_of_panels})
    axes = np.empty((2, len(columns)), dtype=object)  # (measured and fitted, residual) per column
    for k in range(rows_of_panels * per_row):
        row, place = divmod(k, per_row)
        if k < len(columns):
            axes[0, k], axes[1, k] = grid[2 * row, place], grid[2 * row + 1, place]
            axes[1, k].sharex(axes[0, k])
        else:
            grid[2 * row, place].set_visible(False)
            grid[2 * row + 1, place].set_visible(False)
    for k, col in enumerate(columns):
        unit = "A" if col == "CRBAR" else "in"
        top, bottom = axes[0, k], axes[1, k]
        top.plot(x[rows], t[col][rows], "o", ms=4, color="#1f77b4", label="%s measured" % col)
        top.plot(x[rows], t[col + "_fitted"][rows], "-", lw=2, color="#d62728", label="%s fitted" % col)
        top.set_ylabel("%s (%s)" % (col, unit))
        bottom.plot(x[rows], t[col + "_residual"][rows], "o-", ms=3, lw=0.8, color="#555555", label="residual, fitted - measured")
        bottom.axhline(0.0, color="black", lw=0.8)
        bottom.set_ylabel("residual (%s)" % unit)
        bottom.set_xlabel("spin rate RPM (rev/min)" if intervals else "time (s)")
        for ax in (top, bottom):
            ax.grid(True, alpha=0.4)
            ax.legend(fontsize=8)
    fig.suptitle("Warp fit of %s: %s; residual RMS %.3g (in noise units)"
                 % (os.path.basename(r["file"]), _estimates(result), result["residual_rms"]))
    fig.tight_layout()
    return fig, axes


def _estimates(result: Mapping[str, Any]) -> str:
    """The estimates (the parameters of result["start"]) with their standard deviations."""
    parts = []
    for name in result["start"]:
        std = result.get(name + "_stddev")
        unit = " deg" if "phase" in name else " in"
        parts.append("%s %.4g%s" % (name, result[name], " +- %.2g" % std if std is not None else "") + unit)
    return ", ".join(parts)


# ------------------------------------------------------------------ design fronts


def pareto(design: Mapping[str, Any], objectives: Optional[Tuple[str, str]] = None, structure: str = "structure") -> Tuple[Any, Any]:
    """A design search's Pareto front: each candidate as a point of two objectives (columns of
    `design`; both minimized), coloured by its controller structure, the non-dominated ones of
    each structure joined as its front and the overall front drawn as a black step line.

    design : a dict (or pandas DataFrame, or amcd.Table) of equal-length columns, one row per
        candidate: the objective columns (numbers, e.g. "gppp_in" and "peak_sensitivity"),
        and `structure` (str per row, e.g. "pd", "pd+notch"; optional: one structure if the
        column is missing). Other columns are ignored.
    objectives : the two objective column names (x, y); default the first two numeric columns
        other than `structure`. Units come from the name's suffix (_in: in, _a: A, _hz: Hz,
        _db: dB, _pct: %).

    Returns (figure, axes), one Axes.
    """
    if not hasattr(design, "keys") or not hasattr(design, "__getitem__"):
        raise TypeError("design: must be a dict or DataFrame of columns (given %s)" % type(design).__name__)
    names = [str(k) for k in design.keys()]
    if objectives is None:
        numeric = [n for n in names if n != structure and np.asarray(design[n]).dtype.kind in "fiu"]
        if len(numeric) < 2:
            raise ValueError("design: needs two numeric objective columns (has %s)" % ", ".join(names))
        objectives = (numeric[0], numeric[1])
    if len(objectives) != 2:
        raise ValueError("objectives: must name two columns (given %r)" % (objectives,))
    for n in objectives:
        if n not in names:
            raise ValueError("objectives: design has no column %r (columns: %s)" % (n, ", ".join(names)))
    x = np.asarray(design[objectives[0]], dtype=float)
    y = np.asarray(design[objectives[1]], dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError("design: the objective columns must be 1-D and of one length")
    kinds = np.asarray(design[structure]).astype(str) if structure in names else np.full(x.shape, "design")
    if kinds.shape != x.shape:
        raise ValueError("design: column %r must have one entry per row" % structure)
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 6))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, kind in enumerate(sorted(set(kinds.tolist()))):
        pick = (kinds == kind) & np.isfinite(x) & np.isfinite(y)
        c = colours[i % len(colours)]
        ax.plot(x[pick], y[pick], "o", ms=5, alpha=0.45, color=c, label="%s (%d candidates)" % (kind, int(pick.sum())))
        front = _front(x[pick], y[pick])
        ax.plot(x[pick][front], y[pick][front], "-", lw=1.5, color=c, label="%s front" % kind)
    ok = np.isfinite(x) & np.isfinite(y)
    front = _front(x[ok], y[ok])
    ax.step(x[ok][front], y[ok][front], where="post", color="black", lw=2, label="Pareto front (all structures)")
    ax.set_xlabel(_label(objectives[0]))
    ax.set_ylabel(_label(objectives[1]))
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=8)
    ax.set_title("Design search: %d candidates, %d on the front (both objectives minimized)" % (int(ok.sum()), len(front)))
    fig.tight_layout()
    return fig, ax


def _front(x: Any, y: Any) -> Any:
    """Indices of the non-dominated points (x and y minimized), in increasing x."""
    order = np.lexsort((y, x))
    front, best = [], math.inf
    for i in order:
        if y[i] < best:
            front.append(i)
            best = y[i]
    return np.asarray(front, dtype=int)


def _label(name: str) -> str:
    units = {"_in": "in", "_a": "A", "_hz": "Hz", "_db": "dB", "_pct": "%", "_deg": "deg", "_s": "s", "_rpm": "rev/min"}
    for suffix, unit in units.items():
        if name.lower().endswith(suffix):
            return "%s (%s)" % (name, unit)
    return "%s (1)" % name
