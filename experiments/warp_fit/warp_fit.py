#!/usr/bin/env python3
"""Drive `amcd synth-data` + `amcd fit-warp` and summarise how well the warp fit recovers a
known warp: recovery versus noise level, and the coverage (honesty) of the reported standard
deviations.  Standard library only.  Called by run.sh:

    python3 warp_fit.py AMCD OUTDIR

Writes into OUTDIR: recovery.csv, coverage.csv, coverage_summary.csv, start_phase.csv,
model_mismatch.csv, problems.txt,
timing.csv, example_fit.png (by fit-warp --plot), out/example_data.csv, out/example_fit.csv,
out/example_fit.json, out/z_hist_<case>.dat (histograms for plot.gp), out/recovery_<case>.dat.
Environment: INTERVAL_SEEDS (default 100), HISTORY_SEEDS (default 100),
INTERVAL_BUDGET_S (default 420: no new interval-coverage seed is started after this many
seconds of that section), WORKERS (default 2).
"""
import concurrent.futures as cf
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

AMCD, OUT = sys.argv[1], sys.argv[2]
WORK = os.path.join(OUT, "out")
os.makedirs(WORK, exist_ok=True)
TMP = tempfile.mkdtemp(prefix="warp_fit_")
# Run a private copy of the binary, so that a rebuild of build/apps/amcd during the run
# (another session may rebuild it) neither breaks the run nor mixes two versions.
for attempt in range(30):
    try:
        shutil.copy2(AMCD, os.path.join(TMP, "amcd"))
        subprocess.run([os.path.join(TMP, "amcd"), "--help"], capture_output=True, check=True)
        break
    except (OSError, subprocess.CalledProcessError):
        time.sleep(2)
else:
    sys.exit("warp_fit.py: cannot copy and run " + AMCD)
AMCD = os.path.join(TMP, "amcd")
with open(AMCD, "rb") as f:
    import hashlib
    AMCD_SHA = hashlib.sha256(f.read()).hexdigest()
WORKERS = int(os.environ.get("WORKERS", "2"))
INTERVAL_SEEDS = int(os.environ.get("INTERVAL_SEEDS", "100"))
HISTORY_SEEDS = int(os.environ.get("HISTORY_SEEDS", "100"))
INTERVAL_BUDGET_S = float(os.environ.get("INTERVAL_BUDGET_S", "420"))

# ---------------------------------------------------------------- cases (truth)
INTERVAL_TRUTH = {"axial_warp": 0.005}
INTERVAL_CASE = ["--dt", "0.001", "--print-interval", "2", "--rpm-initial", "300",
                 "--rpm-final", "700", "--axial-warp", "0.005"]
INTERVAL_FIT = ["--columns", "GPPP,GPRMS"]           # --fit axial (the default)
FLOOR = 1e-6                                          # in: the absolute floor of variant "floor"

HISTORY_TRUTH = {"axial_warp": 0.004, "radial_warp": 0.0015,
                 "axial_warp_phase": 30.0, "radial_warp_phase": -50.0}
HISTORY_SCHEDULE = ["--dt", "0.0005", "--spin-torque", "0", "--rpm-initial", "700",
                    "--duration", "1.5", "--print-interval", "0.5"]
HISTORY_WARP = ["--axial-warp", "0.004", "--radial-warp", "0.0015",
                "--axial-warp-phase", "30", "--radial-warp-phase", "-50"]
HISTORY_CASE = HISTORY_SCHEDULE + HISTORY_WARP
HISTORY_FIT = ["--fit", "axial,radial,phase"]

INTERVAL_LEVELS = [0.005, 0.01, 0.02, 0.05, 0.10]     # relative
HISTORY_LEVELS = [2e-5, 1e-4, 5e-4]                   # in
COVERAGE_INTERVAL_LEVEL = 0.02
COVERAGE_HISTORY_LEVEL = 1e-4

# fit variants: name -> extra fit-warp options given the noise level
INTERVAL_VARIANTS = {
    "given": lambda r: ["--noise-relative", repr(r)],
    "floor": lambda r: ["--noise-relative", repr(r), "--noise", repr(FLOOR)],
    "estimated": lambda r: [],
}
# the coverage study fits each interval data set with these (the floor variant only in (a))
COVERAGE_INTERVAL_VARIANTS = [v for v in os.environ.get("COVERAGE_INTERVAL_VARIANTS", "given,estimated").split(",") if v]
HISTORY_VARIANTS = {
    "given": lambda s: ["--noise", repr(s)],
    "estimated": lambda s: [],
}


class AmcdError(RuntimeError):
    pass


def run(args, cwd=None):
    p = subprocess.run([AMCD] + args, capture_output=True, text=True, cwd=cwd)
    if p.returncode != 0:
        raise AmcdError("amcd %s\n  exit %d\n%s%s" % (" ".join(args), p.returncode, p.stdout, p.stderr))
    return p.stdout + p.stderr


def synth(case, kind, noise_args, seed, path, cwd=None):
    extra = ["--kind", "history", "--history-every", "4"] if kind == "history" else ["--kind", "intervals"]
    run(["synth-data"] + case + extra + noise_args + ["--seed", str(seed), "--out", path], cwd=cwd)


def fit(data, case, fit_args, variant_args, tag, csv_out=None, plot=None, json_out=None, cwd=None):
    js = json_out or os.path.join(TMP, tag + ".json")
    args = ["fit-warp", "--data", data] + case + fit_args + variant_args + ["--threads", "1", "--json", js]
    if csv_out:
        args += ["--csv", csv_out]
    if plot:
        args += ["--plot", plot]
    text = run(args, cwd=cwd)
    with open(os.path.join(cwd or ".", js)) as f:
        d = json.load(f)
    d["_command"] = "amcd " + " ".join(args)
    d["_stdout"] = text
    return d


def wrap(deg):
    """Angle difference into (-180, 180]."""
    x = math.fmod(deg + 180.0, 360.0)
    if x <= 0:
        x += 360.0
    return x - 180.0


def finite(x):
    return isinstance(x, (int, float)) and math.isfinite(x)


PROBLEMS = []  # amcd misbehaviour seen during the run (NaN, missing stddev, not converged, ...)


def rows_for(d, truth, case, seed, level):
    out = []
    for p, t in truth.items():
        est = d.get(p)
        sd = d.get(p + "_stddev")
        if not finite(est) or not finite(sd):
            PROBLEMS.append("%s seed %s: %s = %r, stddev %r (%s)" % (case, seed, p, est, sd, d["_command"]))
        err = None
        if finite(est):
            err = wrap(est - t) if p.endswith("_phase") else est - t
        z = err / sd if (err is not None and finite(sd) and sd > 0) else float("nan")
        out.append({"case": case, "seed": seed, "noise_level": level, "parameter": p, "truth": t,
                    "estimate": est, "stddev": sd, "error": err, "z": z,
                    "residual_rms": d.get("residual_rms"), "converged": d.get("converged"),
                    "iterations": d.get("iterations")})
    zs = [abs(r["z"]) for r in out if finite(r["z"])]
    if (zs and max(zs) > 5) or (finite(d.get("residual_rms")) and d["residual_rms"] > 1.5):
        PROBLEMS.append("%s seed %s: suspect fit: max |z| %.3g, residual_rms %.4g, stddevs %s (%s)" % (
            case, seed, max(zs) if zs else float("nan"), d.get("residual_rms"),
            ", ".join("%s %.3g" % (r["parameter"], r["stddev"]) for r in out if finite(r["stddev"])), d["_command"]))
    if d.get("converged") is not True:
        PROBLEMS.append("%s seed %s: not converged: %s (%s)" % (case, seed, d.get("termination"), d["_command"]))
    return out


def fmt(x):
    if x is None:
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return "%.6g" % x if math.isfinite(x) else "nan"
    return str(x)


def write_csv(path, rows, cols):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([fmt(r.get(c)) for c in cols])


timing = []
t_start = time.time()


def section(name, t0):
    dt = time.time() - t0
    timing.append((name, dt))
    print("warp_fit: %-28s %6.1f s" % (name, dt), flush=True)


# ---------------------------------------------------------------- (a) recovery
def recovery_interval(level, variant):
    tag = "rec_int_%g_%s" % (level, variant)
    data = os.path.join(TMP, "rec_int_%g.csv" % level)
    d = fit(data, INTERVAL_CASE, INTERVAL_FIT, INTERVAL_VARIANTS[variant](level), tag)
    return rows_for(d, INTERVAL_TRUTH, "interval_" + variant, 1, level)


def recovery_history(level, variant):
    tag = "rec_his_%g_%s" % (level, variant)
    data = os.path.join(TMP, "rec_his_%g.csv" % level)
    d = fit(data, HISTORY_CASE, HISTORY_FIT, HISTORY_VARIANTS[variant](level), tag)
    return rows_for(d, HISTORY_TRUTH, "history_" + variant, 1, level)


t0 = time.time()
for r in INTERVAL_LEVELS:
    synth(INTERVAL_CASE, "intervals", ["--noise-relative", repr(r)], 1, os.path.join(TMP, "rec_int_%g.csv" % r))
for s in HISTORY_LEVELS:
    synth(HISTORY_CASE, "history", ["--noise", repr(s)], 1, os.path.join(TMP, "rec_his_%g.csv" % s))
jobs = [(recovery_interval, r, v) for r in INTERVAL_LEVELS for v in INTERVAL_VARIANTS] + \
       [(recovery_history, s, v) for s in HISTORY_LEVELS for v in HISTORY_VARIANTS]
with cf.ThreadPoolExecutor(WORKERS) as ex:
    results = list(ex.map(lambda j: j[0](j[1], j[2]), jobs))
recovery = [row for rs in results for row in rs]
for row in recovery:
    if row["error"] is not None and not row["parameter"].endswith("_phase"):
        row["rel_error"] = row["error"] / row["truth"]
        row["rel_stddev"] = row["stddev"] / row["truth"] if finite(row["stddev"]) else None
order = {c: i for i, c in enumerate(["interval_given", "interval_floor", "interval_estimated",
                                     "history_given", "history_estimated"])}
recovery.sort(key=lambda r: (order[r["case"]], r["noise_level"], r["parameter"]))
write_csv(os.path.join(OUT, "recovery.csv"), recovery,
          ["case", "noise_level", "parameter", "truth", "estimate", "stddev", "error", "z",
           "rel_error", "rel_stddev", "residual_rms", "converged", "iterations"])
for case in order:
    for par in ("axial_warp", "radial_warp"):
        rs = [r for r in recovery if r["case"] == case and r["parameter"] == par and r.get("rel_error") is not None]
        if not rs:
            continue
        with open(os.path.join(WORK, "recovery_%s_%s.dat" % (case, par)), "w") as f:
            f.write("# noise_level |rel_error| rel_stddev\n")
            for r in rs:
                f.write("%.6g %.6g %.6g\n" % (r["noise_level"], abs(r["rel_error"]), r["rel_stddev"] or float("nan")))
section("recovery", t0)

# ---------------------------------------------------------------- example data-versus-fit plot
t0 = time.time()
# relative paths, run from OUT, so that the files written name no machine path
synth(INTERVAL_CASE, "intervals", ["--noise-relative", repr(COVERAGE_INTERVAL_LEVEL)], 1,
      os.path.join("out", "example_data.csv"), cwd=OUT)
ex = fit(os.path.join("out", "example_data.csv"), INTERVAL_CASE, INTERVAL_FIT,
         INTERVAL_VARIANTS["given"](COVERAGE_INTERVAL_LEVEL), "example",
         csv_out=os.path.join("out", "example_fit.csv"), plot="example_fit.png",
         json_out=os.path.join("out", "example_fit.json"), cwd=OUT)
with open(os.path.join(WORK, "example_fit.txt"), "w") as f:
    f.write(ex["_command"] + "\n" + ex["_stdout"])
section("example fit", t0)

# ---------------------------------------------------------------- start-phase sensitivity (history)
t0 = time.time()
sp_data = os.path.join(TMP, "rec_his_%g.csv" % COVERAGE_HISTORY_LEVEL)
sp_jobs = []
for which in ("radial", "axial"):
    for ph in range(-180, 180, 30):
        a_ph = 30.0 if which == "radial" else float(ph)
        r_ph = float(ph) if which == "radial" else -50.0
        sp_jobs.append((which, ph, a_ph, r_ph))


def start_phase(job):
    which, ph, a_ph, r_ph = job
    case = HISTORY_SCHEDULE + ["--axial-warp", "0.004", "--radial-warp", "0.0015",
                               "--axial-warp-phase", repr(a_ph), "--radial-warp-phase", repr(r_ph)]
    d = fit(sp_data, case, HISTORY_FIT, ["--noise", repr(COVERAGE_HISTORY_LEVEL)], "sp_%s_%d" % (which, ph))
    if not finite(d.get("residual_rms")) or d["residual_rms"] > 1.5:
        PROBLEMS.append("start phase %s %d: residual_rms %.4g, converged %s, axial %.4g (phase sd %.3g), radial %.4g "
                        "(phase sd %.3g) (%s)" % (which, ph, d.get("residual_rms"), d.get("converged"),
                                                  d.get("axial_warp"), d.get("axial_warp_phase_stddev"),
                                                  d.get("radial_warp"), d.get("radial_warp_phase_stddev"), d["_command"]))
    return {"varied": which + "_warp_phase", "start_phase": ph,
            "axial_warp": d.get("axial_warp"), "axial_warp_stddev": d.get("axial_warp_stddev"),
            "axial_warp_phase": d.get("axial_warp_phase"),
            "axial_warp_phase_wrapped": wrap(d.get("axial_warp_phase", float("nan"))),
            "axial_warp_phase_stddev": d.get("axial_warp_phase_stddev"),
            "radial_warp": d.get("radial_warp"), "radial_warp_stddev": d.get("radial_warp_stddev"),
            "radial_warp_phase": d.get("radial_warp_phase"),
            "radial_warp_phase_wrapped": wrap(d.get("radial_warp_phase", float("nan"))),
            "radial_warp_phase_stddev": d.get("radial_warp_phase_stddev"),
            "residual_rms": d.get("residual_rms"), "converged": d.get("converged")}


with cf.ThreadPoolExecutor(WORKERS) as ex_:
    sp_rows = list(ex_.map(start_phase, sp_jobs))
write_csv(os.path.join(OUT, "start_phase.csv"), sp_rows, list(sp_rows[0].keys()))
section("start-phase scan", t0)

# ---------------------------------------------------------------- model mismatch (synthesis != fit model)
# The tests above synthesise and fit with the same model (AB2 plant at the same dt, same
# radial force resolution), so they cannot show model error.  Here the data come from a
# different model than the fit assumes (seed 1, the coverage noise levels).
t0 = time.time()
MISMATCH = [
    # name, kind, synthesis options, fit options
    ("rk4 data, ab2 fit", "intervals", ["--integrator", "rk4"], []),
    ("rk4 data, rk4 fit", "intervals", ["--integrator", "rk4"], ["--integrator", "rk4"]),
    ("rk4 data, ab2 fit", "history", ["--integrator", "rk4"], []),
    ("rk4 data, rk4 fit", "history", ["--integrator", "rk4"], ["--integrator", "rk4"]),
    ("fix-radial data, listing fit", "history", ["--fix-radial"], []),
]


def mismatch(job):
    i, (name, kind, s_opt, f_opt) = job
    data = os.path.join(TMP, "mis_%d.csv" % i)
    if kind == "intervals":
        synth(INTERVAL_CASE + s_opt, kind, ["--noise-relative", repr(COVERAGE_INTERVAL_LEVEL)], 1, data)
        d = fit(data, INTERVAL_CASE + f_opt, INTERVAL_FIT, INTERVAL_VARIANTS["given"](COVERAGE_INTERVAL_LEVEL),
                "mis_%d" % i)
        truth = INTERVAL_TRUTH
    else:
        synth(HISTORY_CASE + s_opt, kind, ["--noise", repr(COVERAGE_HISTORY_LEVEL)], 1, data)
        d = fit(data, HISTORY_CASE + f_opt, HISTORY_FIT, HISTORY_VARIANTS["given"](COVERAGE_HISTORY_LEVEL), "mis_%d" % i)
        truth = HISTORY_TRUTH
    rows = []
    for p, t in truth.items():
        est, sd = d.get(p), d.get(p + "_stddev")
        err = wrap(est - t) if p.endswith("_phase") else est - t
        rows.append({"data_vs_fit": name, "kind": kind, "parameter": p, "truth": t, "estimate": est, "stddev": sd,
                     "error": err, "rel_error": None if p.endswith("_phase") else err / t,
                     "z": err / sd if finite(sd) and sd > 0 else float("nan"),
                     "residual_rms": d.get("residual_rms"), "converged": d.get("converged")})
    return rows


with cf.ThreadPoolExecutor(WORKERS) as ex_:
    mm_rows = [r for rs in ex_.map(mismatch, enumerate(MISMATCH)) for r in rs]
write_csv(os.path.join(OUT, "model_mismatch.csv"), mm_rows, list(mm_rows[0].keys()))
section("model mismatch", t0)

# ---------------------------------------------------------------- (b) coverage
coverage = []


def coverage_history(seed):
    data = os.path.join(TMP, "cov_his_%d.csv" % seed)
    synth(HISTORY_CASE, "history", ["--noise", repr(COVERAGE_HISTORY_LEVEL)], seed, data)
    rows = []
    for v, opt in HISTORY_VARIANTS.items():
        d = fit(data, HISTORY_CASE, HISTORY_FIT, opt(COVERAGE_HISTORY_LEVEL), "cov_his_%d_%s" % (seed, v))
        rows += rows_for(d, HISTORY_TRUTH, "history_" + v, seed, COVERAGE_HISTORY_LEVEL)
    os.remove(data)
    return rows


def coverage_interval(seed):
    data = os.path.join(TMP, "cov_int_%d.csv" % seed)
    synth(INTERVAL_CASE, "intervals", ["--noise-relative", repr(COVERAGE_INTERVAL_LEVEL)], seed, data)
    rows = []
    for v in COVERAGE_INTERVAL_VARIANTS:
        opt = INTERVAL_VARIANTS[v]
        d = fit(data, INTERVAL_CASE, INTERVAL_FIT, opt(COVERAGE_INTERVAL_LEVEL), "cov_int_%d_%s" % (seed, v))
        rows += rows_for(d, INTERVAL_TRUTH, "interval_" + v, seed, COVERAGE_INTERVAL_LEVEL)
    os.remove(data)
    return rows


t0 = time.time()
with cf.ThreadPoolExecutor(WORKERS) as ex_:
    for rs in ex_.map(coverage_history, range(1, HISTORY_SEEDS + 1)):
        coverage += rs
section("coverage, histories", t0)

t0 = time.time()
done_interval = 0
with cf.ThreadPoolExecutor(WORKERS) as ex_:
    pending, next_seed = set(), 1
    while pending or next_seed <= INTERVAL_SEEDS:
        while (len(pending) < WORKERS and next_seed <= INTERVAL_SEEDS
               and time.time() - t0 < INTERVAL_BUDGET_S):
            pending.add(ex_.submit(coverage_interval, next_seed))
            next_seed += 1
        if not pending:
            break
        finished, pending = cf.wait(pending, return_when=cf.FIRST_COMPLETED)
        for fu in finished:
            coverage += fu.result()
            done_interval += 1
section("coverage, intervals (%d seeds)" % done_interval, t0)
if done_interval < INTERVAL_SEEDS:
    print("warp_fit: time budget reached: %d of %d interval seeds" % (done_interval, INTERVAL_SEEDS), flush=True)

case_order = ["interval_given", "interval_floor", "interval_estimated", "history_given", "history_estimated"]
par_order = ["axial_warp", "radial_warp", "axial_warp_phase", "radial_warp_phase"]
coverage.sort(key=lambda r: (case_order.index(r["case"]), par_order.index(r["parameter"]), r["seed"]))
write_csv(os.path.join(OUT, "coverage.csv"), coverage,
          ["case", "seed", "parameter", "truth", "estimate", "stddev", "z", "residual_rms", "converged"])


def wilson(k, n, zc=1.96):
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    den = 1 + zc * zc / n
    c = (p + zc * zc / (2 * n)) / den
    h = zc * math.sqrt(p * (1 - p) / n + zc * zc / (4 * n * n)) / den
    return (c - h, c + h)


def median(v):
    v = sorted(v)
    n = len(v)
    return float("nan") if n == 0 else (v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2]))


summary = []
for case in case_order:
    for par in par_order:
        rs = [r for r in coverage if r["case"] == case and r["parameter"] == par]
        if not rs:
            continue
        zs = [r["z"] for r in rs if finite(r["z"])]
        n = len(rs)
        k1 = sum(1 for z in zs if abs(z) <= 1)
        k2 = sum(1 for z in zs if abs(z) <= 2)
        mz = sum(zs) / len(zs) if zs else float("nan")
        sz = math.sqrt(sum((z - mz) ** 2 for z in zs) / (len(zs) - 1)) if len(zs) > 1 else float("nan")
        errs = [r["error"] for r in rs if r["error"] is not None]
        me = sum(errs) / len(errs)
        se = math.sqrt(sum((e - me) ** 2 for e in errs) / (len(errs) - 1))
        lo, hi = wilson(k2, n)
        summary.append({"case": case, "parameter": par, "fits": n,
                        "within_1sigma": k1 / n, "within_2sigma": k2 / n,
                        "within_2sigma_ci95_lo": lo, "within_2sigma_ci95_hi": hi,
                        "mean_z": mz, "std_z": sz, "median_abs_z": median([abs(z) for z in zs]),
                        "fits_abs_z_gt_5": sum(1 for z in zs if abs(z) > 5),
                        "mean_error": me, "sd_error": se,
                        "median_stddev": median([r["stddev"] for r in rs if finite(r["stddev"])]),
                        "min_stddev": min([r["stddev"] for r in rs if finite(r["stddev"])], default=float("nan")),
                        "not_converged": sum(1 for r in rs if r["converged"] is not True)})
write_csv(os.path.join(OUT, "coverage_summary.csv"), summary, list(summary[0].keys()))

# histograms of z for plot.gp (bins of 0.25 in [-5, 5]; the rest counted as out of range)
W, LO, HI = 0.25, -5.0, 5.0
nb = int(round((HI - LO) / W))
for case in case_order:
    for par in ("axial_warp", "radial_warp"):
        zs = [r["z"] for r in coverage if r["case"] == case and r["parameter"] == par and finite(r["z"])]
        if not zs:
            continue
        counts = [0] * nb
        out_of_range = 0
        for z in zs:
            i = int(math.floor((z - LO) / W))
            if 0 <= i < nb:
                counts[i] += 1
            else:
                out_of_range += 1
        with open(os.path.join(WORK, "z_hist_%s_%s.dat" % (case, par)), "w") as f:
            f.write("# fits %d out_of_range %d\n" % (len(zs), out_of_range))
            for i, c in enumerate(counts):
                f.write("%.4f %.6f %d\n" % (LO + (i + 0.5) * W, c / (len(zs) * W), c))
        with open(os.path.join(WORK, "z_hist_%s_%s.meta" % (case, par)), "w") as f:
            f.write("%d %d\n" % (len(zs), out_of_range))

# titles for plot.gp
with open(os.path.join(WORK, "plotvars.gp"), "w") as f:
    for s in summary:
        if s["parameter"] in ("axial_warp", "radial_warp"):
            meta = open(os.path.join(WORK, "z_hist_%s_%s.meta" % (s["case"], s["parameter"]))).read().split()
            f.write('t_%s_%s = "%d fits, %.0f%% within 2{/Symbol s}, mean z %.2f, sd z %.2f%s"\n' % (
                s["case"], s["parameter"], s["fits"], 100 * s["within_2sigma"], s["mean_z"], s["std_z"],
                (", %s outside [-5,5]" % meta[1]) if meta[1] != "0" else ""))

total = time.time() - t_start
timing.append(("total (python driver)", total))
with open(os.path.join(OUT, "timing.csv"), "w") as f:
    f.write("section,seconds\n")
    for name, s in timing:
        f.write("%s,%.1f\n" % (name, s))
    f.write("interval_seeds_done,%d\n" % done_interval)
    f.write("amcd_sha256,%s\n" % AMCD_SHA)

# ---------------------------------------------------------------- console summary
print("\nrecovery (seed 1):")
print("%-20s %8s %-18s %12s %10s %11s %8s" % ("case", "noise", "parameter", "estimate", "stddev", "error", "z"))
for r in recovery:
    print("%-20s %8g %-18s %12.6g %10.3g %11.3g %8.2f" % (r["case"], r["noise_level"], r["parameter"],
                                                        r["estimate"], r["stddev"], r["error"], r["z"]))
print("\nmodel mismatch (seed 1):")
for r in mm_rows:
    print("%-30s %-9s %-18s %12.6g %10.3g %11.3g %9.1f  residual_rms %.3f" % (
        r["data_vs_fit"], r["kind"], r["parameter"], r["estimate"], r["stddev"], r["error"], r["z"], r["residual_rms"]))
print("\ncoverage:")
print("%-20s %-18s %5s %7s %7s %8s %7s %6s" % ("case", "parameter", "fits", "1sigma", "2sigma", "mean z", "std z", "|z|>5"))
for s in summary:
    print("%-20s %-18s %5d %7.2f %7.2f %8.2f %7.2f %6d" % (s["case"], s["parameter"], s["fits"], s["within_1sigma"],
                                                         s["within_2sigma"], s["mean_z"], s["std_z"], s["fits_abs_z_gt_5"]))
if PROBLEMS:
    print("\nsuspect amcd results (%d, all in problems.txt); first lines:" % len(PROBLEMS))
    for p in PROBLEMS[:8]:
        print("  " + p.replace(TMP + os.sep, "")[:220])
with open(os.path.join(OUT, "problems.txt"), "w") as f:
    for p in PROBLEMS:
        f.write(p.replace(TMP + os.sep, "").replace(OUT + os.sep, "") + "\n")
shutil.rmtree(TMP, ignore_errors=True)
