#!/usr/bin/env python3
"""Yield table, per-dt breakdown, histogram and bar data for plot.gp, and the sweep throughput,
from the `amcd sweep` outputs in out/ (standard library only).

Usage (run.sh calls it from this folder): python3 yield.py
Reads  out/{listing,tuned,listing_rk4,tuned_rk4}.csv (+ .summary.json), out/sweep_runs.log, out/linearize/*.json, out/campbell/*.json
Writes yield.csv, yield_by_dt.csv, margins.csv, campbell.csv, throughput.csv, out/bars.dat, out/by_dt.dat,
       out/hist_gprms.dat, out/hist_cru.dat, out/cru_pinned.gp, out/checks.txt
"""
import csv
import json
import math
import os
import re
import sys

here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "out")

STUDIES = [  # (study file stem, controller, integrator)
    ("listing", "listing", "ab2"),
    ("tuned", "tuned", "ab2"),
    ("listing_rk4", "listing", "rk4x4"),
    ("tuned_rk4", "tuned", "rk4x4"),
]
METRICS = ["gprms", "gppp", "cru"]


def read_rows(stem):
    with open(os.path.join(out, stem + ".csv"), newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    return float(s) if s not in ("", None) else None


def percentile(values, p):
    """Linear interpolation between order statistics (the definition amcd sweep uses)."""
    v = sorted(values)
    if not v:
        return float("nan")
    x = p * (len(v) - 1)
    k = int(x)
    return v[k] + (x - k) * (v[k + 1] - v[k]) if k + 1 < len(v) else v[k]


def flags(r):
    """Per-case pass/fail, with amcd sweep's own definitions (summary.json's yield)."""
    td = r["touchdown"] == "1" or r["status"] == "no_equilibrium"
    sat = num(r["saturation_pct"]) is not None and num(r["saturation_pct"]) > 0.0
    unstable_sampled = r["first_unstable_sampled"] != ""
    unstable_sim = r["first_unstable_simulation"] != ""
    good = r["status"] == "ok" and not td and not sat and not unstable_sampled
    return td, sat, unstable_sampled, unstable_sim, good


def summary(rows):
    n = len(rows)
    f = [flags(r) for r in rows]
    s = {
        "n": n,
        "no_touchdown": 1 - sum(x[0] for x in f) / n,
        "no_saturation": 1 - sum(x[1] for x in f) / n,
        "stable_sampled": 1 - sum(x[2] for x in f) / n,
        "stable_simulation": 1 - sum(x[3] for x in f) / n,
        "all": sum(x[4] for x in f) / n,
        "touchdowns": sum(x[0] for x in f),
    }
    for m in METRICS:
        v = [num(r[m]) for r in rows if num(r[m]) is not None]
        for p, name in ((0.05, "p05"), (0.5, "p50"), (0.95, "p95")):
            s[f"{m}_{name}"] = percentile(v, p)
    return s


def main():
    data = {stem: read_rows(stem) for stem, _, _ in STUDIES}
    checks = []

    # Paired design: the same seed gives case i the same draws in every study.
    for a, b in (("listing", "tuned"), ("listing", "listing_rk4"), ("tuned", "tuned_rk4")):
        ra = {r["case"]: r for r in data[a]}
        same = all(ra[r["case"]][k] == r[k] for r in data[b] for k in ("mass", "bias_current", "axial_warp", "dt"))
        checks.append(f"draws of {b} identical to {a} for the shared cases: {same}")

    # Cross-check our yields and percentiles against amcd sweep's own summary.json.
    for stem, _, _ in STUDIES:
        with open(os.path.join(out, stem + ".csv.summary.json")) as f:
            j = json.load(f)
        s = summary(data[stem])
        bad = []
        for ours, theirs in (("no_touchdown", "no_touchdown"), ("no_saturation", "no_saturation"),
                             ("stable_sampled", "stable"), ("all", "all")):
            if abs(s[ours] - j["yield"][theirs]) > 1e-12:
                bad.append(f"yield {theirs}: ours {s[ours]} vs summary {j['yield'][theirs]}")
        for m in METRICS:
            for p in ("p05", "p50", "p95"):
                t = j["percentiles"][m][p]
                if abs(s[f"{m}_{p}"] - t) > 1e-9 * max(1.0, abs(t)):
                    bad.append(f"{m} {p}: ours {s[f'{m}_{p}']} vs summary {t}")
        checks.append(f"{stem}: yields and percentiles match summary.json: {not bad}" + "".join("\n  " + x for x in bad))
        statuses = {}
        for r in data[stem]:
            statuses[r["status"]] = statuses.get(r["status"], 0) + 1
        nan = sum(1 for r in data[stem] for k in ("gprms", "gppp", "cru") if r[k].lower() in ("nan", "inf", "-inf"))
        checks.append(f"{stem}: status counts {statuses}; non-finite metric cells {nan}")

    # yield.csv: the full studies, then the first 100 draws with AB2 and RK4 x4 side by side.
    n_rk4 = len(data["tuned_rk4"])
    table = []
    for stem, ctrl, integ in STUDIES[:2]:
        table.append((ctrl, integ, f"0-{len(data[stem]) - 1}", summary(data[stem])))
    for stem, ctrl, integ in STUDIES:
        rows = [r for r in data[stem] if int(r["case"]) < n_rk4]
        table.append((ctrl, integ, f"0-{n_rk4 - 1}", summary(rows)))
    cols = ["no_touchdown", "no_saturation", "stable_sampled", "stable_simulation", "all"]
    with open(os.path.join(here, "yield.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["controller", "integrator", "cases", "n"] + ["yield_" + c for c in cols] + ["touchdowns"] +
                   [f"{m}_{p}" for m in METRICS for p in ("p05", "p50", "p95")])
        for ctrl, integ, cases, s in table:
            w.writerow([ctrl, integ, cases, s["n"]] + [f"{s[c]:.3f}" for c in cols] + [s["touchdowns"]] +
                       [f"{s[f'{m}_{p}']:.5g}" for m in METRICS for p in ("p05", "p50", "p95")])

    # yield_by_dt.csv: 0.1 ms bins of the drawn sample period.
    edges = [0.0005 + 0.0001 * k for k in range(11)]
    by_dt = []
    for k in range(10):
        lo, hi = edges[k], edges[k + 1]
        line = {"dt_lo_ms": lo * 1e3, "dt_hi_ms": hi * 1e3}
        for stem, _, _ in STUDIES:
            rows = [r for r in data[stem] if lo <= float(r["dt"]) < hi]
            if rows:
                s = summary(rows)
                line[stem] = s
            else:
                line[stem] = None
        by_dt.append(line)
    with open(os.path.join(here, "yield_by_dt.csv"), "w", newline="") as f:
        w = csv.writer(f)
        head = ["dt_lo_ms", "dt_hi_ms"]
        for stem, _, _ in STUDIES:
            head += [f"{stem}_n", f"{stem}_all", f"{stem}_stable_simulation", f"{stem}_no_saturation",
                     f"{stem}_no_touchdown", f"{stem}_gprms_p50"]
        w.writerow(head)
        for line in by_dt:
            row = [f"{line['dt_lo_ms']:.1f}", f"{line['dt_hi_ms']:.1f}"]
            for stem, _, _ in STUDIES:
                s = line[stem]
                row += ([s["n"], f"{s['all']:.3f}", f"{s['stable_simulation']:.3f}", f"{s['no_saturation']:.3f}",
                         f"{s['no_touchdown']:.3f}", f"{s['gprms_p50']:.4g}"] if s else [0, "", "", "", "", ""])
            w.writerow(row)
    with open(os.path.join(out, "by_dt.dat"), "w") as f:
        f.write("# dt_mid_ms  all(listing tuned listing_rk4 tuned_rk4)  stable_simulation(same order)\n")
        for line in by_dt:
            mid = 0.5 * (line["dt_lo_ms"] + line["dt_hi_ms"])
            vals = [line[s]["all"] if line[s] else "NaN" for s, _, _ in STUDIES]
            sims = [line[s]["stable_simulation"] if line[s] else "NaN" for s, _, _ in STUDIES]
            f.write(" ".join(str(x) for x in [f"{mid:.2f}"] + vals + sims) + "\n")

    # Where the tuned gains' AB2 simulation loses stability, in dt.
    for stem in ("listing", "tuned"):
        st = [float(r["dt"]) for r in data[stem] if r["first_unstable_simulation"] == ""]
        un = [(float(r["dt"]), float(r["first_unstable_simulation"])) for r in data[stem] if r["first_unstable_simulation"] != ""]
        un0 = [d for d, rpm in un if rpm == 0.0]
        msg = f"{stem}: simulation-stable dt up to {max(st) * 1e3:.4f} ms" if st else f"{stem}: no simulation-stable case"
        if un:
            msg += (f"; unstable from dt {min(d for d, _ in un) * 1e3:.4f} ms (first unstable rpm {min(r for _, r in un):g}"
                    f"..{max(r for _, r in un):g}); unstable already at 0 rpm from dt "
                    f"{(min(un0) * 1e3 if un0 else float('nan')):.4f} ms")
        ss = [float(r["dt"]) for r in data[stem] if r["first_unstable_sampled"] != ""]
        msg += f"; sampled-loop unstable cases {len(ss)}"
        sat_stable = [r for r in data[stem] if r["first_unstable_simulation"] == "" and flags(r)[1]]
        msg += f"; saturated although simulation-stable: {len(sat_stable)}"
        td_ok = [r for r in data[stem] if flags(r)[0] and r["first_unstable_simulation"] == ""]
        msg += f"; touchdown although simulation-stable: {len(td_ok)}"
        checks.append(msg)
    sens = max(abs(float(a["sensitivity_peak"]) / float(b["sensitivity_peak"]) - 1) for a, b in zip(data["listing"], data["tuned"]))
    checks.append(f"largest relative difference of sensitivity_peak between listing and tuned gains, same draw: {sens:.2g}")

    # Which tolerance drives each metric: correlation over the simulation-stable cases.
    def corr(x, y):
        mx, my = sum(x) / len(x), sum(y) / len(y)
        sx = math.sqrt(sum((a - mx) ** 2 for a in x)); sy = math.sqrt(sum((b - my) ** 2 for b in y))
        return sum((a - mx) * (b - my) for a, b in zip(x, y)) / (sx * sy)
    for stem, _, _ in STUDIES:
        rows = [r for r in data[stem] if r["first_unstable_simulation"] == ""]
        for m in ("gprms", "cru", "crbar"):
            y = [float(r[m]) for r in rows]
            checks.append(f"correlation {stem} ({len(rows)} simulation-stable cases) {m}: " + ", ".join(
                f"{p} {corr([float(r[p]) for r in rows], y):+.2f}" for p in ("mass", "bias_current", "axial_warp", "dt")))

    # Paired AB2 vs RK4 x4 (same draws): ratio of the largest GPRMS, by dt.
    for ctrl in ("listing", "tuned"):
        ab2 = {r["case"]: r for r in data[ctrl]}
        for lo, hi in ((0.5, 0.75), (0.75, 1.0), (1.0, 1.25), (1.25, 1.5)):
            ratios = [float(r["gprms"]) / float(ab2[r["case"]]["gprms"]) for r in data[ctrl + "_rk4"]
                      if lo <= float(r["dt"]) * 1e3 < hi]
            checks.append(f"{ctrl}: GPRMS RK4x4 / AB2, dt {lo}-{hi} ms ({len(ratios)} cases): min {min(ratios):.3f} "
                          f"median {percentile(ratios, 0.5):.3f} max {max(ratios):.3f}")

    # Touchdown and saturation of the tuned gains (AB2) by dt bin.
    for k in range(10):
        lo = 0.5 + 0.1 * k
        b = [r for r in data["tuned"] if lo <= float(r["dt"]) * 1e3 < lo + 0.1]
        checks.append(f"tuned AB2 dt {lo:.1f}-{lo + 0.1:.1f} ms: {len(b)} cases, touchdown {sum(flags(r)[0] for r in b)}, "
                      f"saturated {sum(flags(r)[1] for r in b)}, simulation unstable {sum(flags(r)[3] for r in b)} "
                      f"(at 0 rpm {sum(1 for r in b if r['first_unstable_simulation'] != '' and float(r['first_unstable_simulation']) == 0)}), "
                      f"median saturation {percentile([float(r['saturation_pct']) for r in b], 0.5):.1f} % of samples")

    # margins.csv: axial-loop margins of the sampled (hardware) model, from `amcd linearize --json`.
    lin = os.path.join(out, "linearize")
    if os.path.isdir(lin):
        with open(os.path.join(here, "margins.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["controller", "dt_ms", "rpm", "sampled_stable", "simulation_stable", "axial_peak_S",
                        "axial_peak_hz", "axial_zone", "axial_gm_upper_db", "axial_gm_lower_db", "axial_pm_deg",
                        "axial_crossover_hz", "worst_loop", "worst_peak_S", "worst_zone"])
            for ctrl in ("listing", "tuned"):
                for dt in ("0.0005", "0.001", "0.0015"):
                    for rpm in ("0", "560", "1000"):
                        path = os.path.join(lin, f"{ctrl}_dt{dt}_rpm{rpm}.json")
                        if not os.path.exists(path):
                            continue
                        with open(path) as g:
                            j = json.load(g)
                        loops = j["sensitivity"]["sampled"]
                        a = next(x for x in loops if x["loop"] == "axial A")
                        worst = max(loops, key=lambda x: x["peak_sensitivity"])
                        fmt = lambda v, spec: "" if v is None else format(v, spec)
                        w.writerow([ctrl, float(dt) * 1e3, rpm, j["stable"]["sampled"], j["stable"]["simulation"],
                                    fmt(a["peak_sensitivity"], ".3f"), fmt(a["peak_frequency_hz"], ".1f"), a["iso_zone"],
                                    fmt(a["gain_margin_upper_db"], ".2f"), fmt(a["gain_margin_lower_db"], ".2f"),
                                    fmt(a["phase_margin_deg"], ".1f"), fmt(a["gain_crossover_hz"], ".1f"),
                                    worst["loop"], fmt(worst["peak_sensitivity"], ".3f"), worst["iso_zone"]])

    # Bars and histograms for plot.gp.
    labels = ["no touchdown", "no saturation", "sampled stable", "AB2 sim. stable", "all"]
    with open(os.path.join(out, "bars.dat"), "w") as f:
        f.write("# yield  listing_ab2_1000 tuned_ab2_1000 listing_rk4_100 tuned_rk4_100\n")
        full = {stem: summary(data[stem]) for stem, _, _ in STUDIES}
        for lab, c in zip(labels, cols):
            f.write(f'"{lab}" ' + " ".join(f"{100 * full[s][c]:.2f}" for s, _, _ in STUDIES) + "\n")

    def hist(name, metric, edges, transform=lambda x: x):
        with open(os.path.join(out, name), "w") as f:
            f.write(f"# {metric}{' (log10 of mil)' if metric == 'gprms' else ' (A)'}: bin_lo bin_hi bin_mid counts(listing tuned listing_rk4 tuned_rk4) as % of each study\n")
            for k in range(len(edges) - 1):
                lo, hi = edges[k], edges[k + 1]
                counts = []
                for stem, _, _ in STUDIES:
                    v = [transform(num(r[metric])) for r in data[stem] if num(r[metric]) is not None]
                    last = k == len(edges) - 2
                    c = sum(1 for x in v if lo <= x < hi or (last and x == hi))
                    counts.append(100.0 * c / len(data[stem]))
                f.write(f"{lo:.6g} {hi:.6g} {0.5 * (lo + hi):.6g} " + " ".join(f"{c:.2f}" for c in counts) + "\n")

    # GPRMS in mil on a log axis: 0.02-decade bins; CRU in A, 0.25 A bins up to CRLIM.
    all_g = [num(r["gprms"]) * 1e3 for s, _, _ in STUDIES for r in data[s] if num(r["gprms"]) is not None]
    lo, hi = math.floor(math.log10(min(all_g)) * 50) / 50, math.ceil(math.log10(max(all_g)) * 50) / 50
    hist("hist_gprms.dat", "gprms", [lo + 0.02 * k for k in range(int(round((hi - lo) / 0.02)) + 1)],
         lambda x: math.log10(x * 1e3))
    all_c = [num(r["cru"]) for s, _, _ in STUDIES for r in data[s] if num(r["cru"]) is not None]
    c0 = math.floor(min(all_c) * 4) / 4
    with open(os.path.join(out, "cru_pinned.gp"), "w") as f:
        pinned = {s: 100.0 * sum(1 for r in data[s] if num(r["cru"]) is not None and num(r["cru"]) >= 30.0) / len(data[s])
                  for s, _, _ in STUDIES}
        f.write("".join(f"pinned_{s} = {v:.1f}\n" for s, v in pinned.items()))
    hist("hist_cru.dat", "cru", [c0 + 0.25 * k for k in range(int(round((30.25 - c0) / 0.25)) + 1)])

    # Throughput, from the sweeps' own stderr line.
    pat = re.compile(r"amcd sweep: (\d+) cases computed in ([\d.]+) s \(([\d.]+) cases/s\) on (\d+) rank\(s\) x (\d+) thread")
    with open(os.path.join(here, "throughput.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["study", "cases_computed", "seconds", "cases_per_s", "ranks", "threads"])
        try:
            lines = open(os.path.join(out, "sweep_runs.log")).read().splitlines()
        except FileNotFoundError:
            lines = []
        for line in lines:
            stem, _, text = line.partition("\t")
            m = pat.search(text)
            if m and int(m.group(1)) > 0:  # a --resume with nothing left to do computes 0 cases
                w.writerow([stem] + list(m.groups()))

    # campbell.csv: first unstable rpm of each linear model at the nominal tolerances, versus dt.
    camp = os.path.join(out, "campbell")
    if os.path.isdir(camp):
        found = []
        for name in os.listdir(camp):
            m = re.fullmatch(r"(listing|tuned)_dt([\d.]+)\.json", name)
            if m:
                found.append((m.group(1), float(m.group(2)), name))
        with open(os.path.join(here, "campbell.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["controller", "dt_ms", "first_unstable_rpm_sampled", "first_unstable_rpm_simulation",
                        "simulation_boundary_rpm", "simulation_mode", "simulation_mode_hz"])
            for ctrl, dt, name in sorted(found):
                with open(os.path.join(camp, name)) as g:
                    j = json.load(g)
                fu, sb, mode = j["first_unstable_rpm"], j["stability_boundary_rpm"], j["first_unstable_mode"]["simulation"]
                fmt = lambda v: "" if v is None else f"{v:.1f}"
                w.writerow([ctrl, f"{dt * 1e3:g}", fmt(fu["sampled"]), fmt(fu["simulation"]), fmt(sb["simulation"]),
                            mode["label"] if mode else "", f"{mode['frequency_hz']:.1f}" if mode else ""])

    with open(os.path.join(out, "checks.txt"), "w") as f:
        f.write("\n".join(checks) + "\n")
    print("\n".join(checks))
    with open(os.path.join(here, "yield.csv")) as f:
        print(f.read(), end="")


if __name__ == "__main__":
    sys.exit(main())
