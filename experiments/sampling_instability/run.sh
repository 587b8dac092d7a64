#!/usr/bin/env bash
# The listing's integration instability versus the real sampled controller.
# For each sample period dt, `amcd campbell` gives the stability boundary (rpm) of the
# continuous (analog PD), sampled (real sampled-data loop) and simulation (the listing's
# AB2 integration at dt) models; the nonlinear simulator then checks the simulation
# boundary at dt 0.002 and 0.0025 s.
# Usage (from anywhere): bash experiments/sampling_instability/run.sh
# Writes, next to this script: out/campbell_<dt>.json, out/history_<dt>_<rpm>.csv,
# boundaries.csv, fit.csv, nonlinear_check.csv, boundaries.png.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
# root, amcd (built if missing), python3 and gnuplot checked:
source "$here/../../scripts/experiment_env.sh"

dts=(0.0005 0.00075 0.001 0.00125 0.0015 0.00175 0.002 0.00225 0.0025)
check_dts=(0.002 0.0025)

mkdir -p "$here/out"

# 1. Campbell sweeps, one JSON summary per dt.
for dt in "${dts[@]}"; do
    echo "campbell --dt $dt"
    "$amcd" campbell --dt "$dt" --rpm-min 0 --rpm-max 6000 --rpm-step 10 \
        --json "$here/out/campbell_$dt.json" >/dev/null
done

# 2. boundaries.csv (refined stability_boundary_rpm; empty cell = stable over the sweep)
#    and fit.csv (least-squares fit of boundary = c/dt^p in log-log, per model).
python3 - "$here" "${dts[@]}" <<'EOF'
import json, math, os, sys
here, dts = sys.argv[1], sys.argv[2:]

def cell(v, fmt="{:.4f}"):
    return "" if v is None else fmt.format(v)

rows = []
for dt in dts:
    with open(os.path.join(here, "out", f"campbell_{dt}.json")) as f:
        j = json.load(f)
    b, m = j["stability_boundary_rpm"], j["first_unstable_mode"]
    rows.append((float(dt), b["continuous"], b["sampled"], b["simulation"],
                 m.get("sampled"), m.get("simulation")))

with open(os.path.join(here, "boundaries.csv"), "w") as f:
    f.write("dt_s,continuous_rpm,sampled_rpm,simulation_rpm,sampled_mode,sampled_hz,"
            "simulation_mode,simulation_hz,ratio_simulation_to_sampled\n")
    for dt, c, s, sim, ms, msim in rows:
        ratio = sim / s if (s is not None and sim is not None) else None
        f.write(",".join([
            f"{dt:g}", cell(c), cell(s), cell(sim),
            "" if ms is None else ms["label"], "" if ms is None else f"{ms['frequency_hz']:.2f}",
            "" if msim is None else msim["label"], "" if msim is None else f"{msim['frequency_hz']:.2f}",
            cell(ratio)]) + "\n")

def fit(pairs):
    # log B = log c - p log dt
    xs = [math.log(dt) for dt, _ in pairs]
    ys = [math.log(b) for _, b in pairs]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    ss_res = sum((y - (my + slope * (x - mx))) ** 2 for x, y in zip(xs, ys))
    ss_tot = sum((y - my) ** 2 for y in ys)
    return -slope, math.exp(my - slope * mx), 1 - ss_res / ss_tot, n, min(d for d, _ in pairs), max(d for d, _ in pairs)

fits = []
samp = [(dt, s) for dt, _, s, _, _, _ in rows if s is not None]
simu = [(dt, sim) for dt, _, _, sim, _, _ in rows if sim is not None]
both = [(dt, sim) for dt, _, s, sim, _, _ in rows if s is not None and sim is not None]
if len(samp) >= 2: fits.append(("sampled", *fit(samp)))
if len(simu) >= 2: fits.append(("simulation", *fit(simu)))
if len(both) >= 2 and len(both) != len(simu): fits.append(("simulation_same_dts_as_sampled", *fit(both)))
with open(os.path.join(here, "fit.csv"), "w") as f:
    f.write("model,p,c_rpm_s_p,r2,points,dt_min_s,dt_max_s\n")
    for name, p, c, r2, n, lo, hi in fits:
        f.write(f"{name},{p:.4f},{c:.6g},{r2:.5f},{n},{lo:g},{hi:g}\n")
        print(f"fit {name}: boundary ~ {c:.4g}/dt^{p:.3f} (R^2 {r2:.4f}, {n} points, dt {lo:g}..{hi:g} s)")
EOF

# 3. Nonlinear check of the simulation boundary B: rpm 0.99*B and 1.01*B, 8 s at constant rpm.
echo "dt_s,rpm,growth_ratio,verdict" > "$here/nonlinear_check.csv"
for dt in "${check_dts[@]}"; do
    rpms=$(python3 -c 'import json,sys; b=json.load(open(sys.argv[1]))["stability_boundary_rpm"]["simulation"]; print("%.4f %.4f" % (0.99*b, 1.01*b))' \
        "$here/out/campbell_$dt.json")
    for rpm in $rpms; do
        hist="$here/out/history_${dt}_${rpm}.csv"
        echo "simulate --dt $dt --rpm-initial $rpm"
        "$amcd" simulate --dt "$dt" --spin-torque 0 --rpm-initial "$rpm" --duration 8 --print-interval 1 \
            --axial-warp 0 --radial-warp 0 --set-point-step-a 0.00001 --report none --history "$hist"
        python3 - "$hist" "$dt" "$rpm" >> "$here/nonlinear_check.csv" <<'EOF'
import csv, sys
path, dt, rpm = sys.argv[1:]
with open(path) as f:
    rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
def p2p(lo, hi):
    v = [float(r["TH1"]) for r in rows if lo <= float(r["TIME"]) < hi]
    if not v:
        sys.exit(f"run.sh: no TH1 samples in [{lo},{hi}) of {path} (did the run stop early?)")
    return max(v) - min(v)
ratio = p2p(7.0, 8.0) / p2p(0.0, 0.25)
print(f"{dt},{rpm},{ratio:.6g},{'decays' if ratio < 1 else 'grows'}")
EOF
    done
done
# The per-sample histories are only needed for the ratio; drop them to keep out/ small.
rm -f "$here"/out/history_*.csv

# 4. The figure (pngcairo if available, else png).
term=png
if gnuplot -e "set terminal" 2>&1 | grep -q pngcairo; then term=pngcairo; fi
(cd "$here" && gnuplot -e "term='$term'" plot.gp)

echo
column -s, -t < "$here/boundaries.csv" 2>/dev/null || cat "$here/boundaries.csv"
echo
column -s, -t < "$here/nonlinear_check.csv" 2>/dev/null || cat "$here/nonlinear_check.csv"
echo "wrote boundaries.csv, fit.csv, nonlinear_check.csv, boundaries.png and out/ in $here"
