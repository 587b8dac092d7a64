#!/usr/bin/env bash
# Warp-to-gap transmissibility (axial 2/rev) of the AMCD rim: the linear prediction of
# station A's peak-to-peak gap (GPPP) versus the nonlinear simulation.
#  1. `amcd campbell --transmissibility`: |GAA|/WAL of the sampled (ZOH plant + listing PD)
#     and continuous (analog PD) models and the GPPP they predict, 0..1000 rpm every 10 rpm,
#     plus a 1-rpm sweep over 500..650 rpm to locate the peaks.
#  2. Nonlinear runs at constant speed (spin torque 0, 4 s, print interval 1 s): RK4 x4
#     substeps and the listing's AB2; GPPP of the last (settled) interval.
#  3. The listing's spin-up (default case, 0 -> 1000 rpm, print interval 10 s).
# Writes, next to this script: comparison.csv, transmissibility.png, out/*.
# Usage (from anywhere): bash experiments/transmissibility/run.sh
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
# root, amcd (built if missing), python3 and gnuplot checked:
source "$here/../../scripts/experiment_env.sh"

out="$here/out"
mkdir -p "$out"

# Constant-speed rpm values (denser near the resonance at ~560 rpm).
rpms=(50 100 150 200 300 400 450 500 520 540 550 560 570 580 590 600 620 650 700 750 800 850 900 950 1000)

# 1. Linear transmissibility.
echo "campbell: transmissibility 0..1000 rpm (10 rpm) and 500..650 rpm (1 rpm)"
"$amcd" campbell --dt 0.0005 --rpm-min 0 --rpm-max 1000 --rpm-step 10 \
    --transmissibility "$out/transmissibility.csv" --no-refine >/dev/null
"$amcd" campbell --dt 0.0005 --rpm-min 500 --rpm-max 650 --rpm-step 1 \
    --transmissibility "$out/transmissibility_fine.csv" --no-refine >/dev/null

# 2. Nonlinear, constant speed.
echo "simulate: constant speed at ${#rpms[@]} rpm values, rk4 x4 and ab2"
for r in "${rpms[@]}"; do
    "$amcd" simulate --spin-torque 0 --rpm-initial "$r" --duration 4 --print-interval 1 \
        --integrator rk4 --substeps 4 --report none --csv "$out/const_rk4_$r.csv"
    "$amcd" simulate --spin-torque 0 --rpm-initial "$r" --duration 4 --print-interval 1 \
        --report none --csv "$out/const_ab2_$r.csv"
done

# Step-size check of the RK4 reference at the peak: 16 substeps instead of 4.
"$amcd" simulate --spin-torque 0 --rpm-initial 560 --duration 4 --print-interval 1 \
    --integrator rk4 --substeps 16 --report none --csv "$out/const_rk4x16_560.csv"

# 3. The listing's spin-up.
echo "simulate: listing spin-up 0 -> 1000 rpm"
"$amcd" simulate --report none --csv "$out/spinup_raw.csv"

# 4. Tables.
python3 - "$here" "${rpms[@]}" <<'PY'
import csv, os, sys

here, rpms = sys.argv[1], [int(r) for r in sys.argv[2:]]
out = os.path.join(here, "out")

def rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))

tr = {round(float(r["rpm"])): r for r in rows(os.path.join(out, "transmissibility.csv"))}
fine = rows(os.path.join(out, "transmissibility_fine.csv"))

def last_two(path):
    rs = rows(path)
    rpm_first, rpm_last = float(rs[0]["RPM"]), float(rs[-1]["RPM"])
    if abs(rpm_last - rpm_first) > 1e-6 * max(1.0, rpm_first):
        sys.exit(f"{path}: speed not constant ({rpm_first} -> {rpm_last})")
    return float(rs[-1]["GPPP"]), float(rs[-2]["GPPP"])

def rel(a, b):
    return (a - b) / b

cols = ["rpm", "gppp_pred_sampled_in", "gppp_pred_continuous_in", "gppp_rk4_in", "gppp_ab2_in",
        "relerr_rk4_vs_sampled", "relerr_rk4_vs_continuous", "relerr_ab2_vs_sampled",
        "relerr_ab2_vs_rk4", "relerr_ab2_vs_continuous", "rk4_settle_rel", "ab2_settle_rel"]
table = []
for r in rpms:
    ps = float(tr[r]["gppp_predicted_in"])
    pc = float(tr[r]["gppp_predicted_continuous_in"])
    k, k_prev = last_two(os.path.join(out, f"const_rk4_{r}.csv"))
    a, a_prev = last_two(os.path.join(out, f"const_ab2_{r}.csv"))
    table.append([r, ps, pc, k, a, rel(k, ps), rel(k, pc), rel(a, ps), rel(a, k), rel(a, pc),
                  abs(k - k_prev) / k, abs(a - a_prev) / a])
    if abs(k - k_prev) / k > 1e-3 or abs(a - a_prev) / a > 1e-3:
        print(f"warning: {r} rpm not settled after 4 s", file=sys.stderr)

with open(os.path.join(here, "comparison.csv"), "w") as f:
    f.write(",".join(cols) + "\n")
    for t in table:
        f.write(f"{t[0]}," + ",".join(f"{v:.6e}" for v in t[1:]) + "\n")

# Spin-up: one row per print interval (skip the TIME = 0 row); the interval spans
# rpm_start..rpm_end, its GPPP is the max-min of the gap over it.
sp = rows(os.path.join(out, "spinup_raw.csv"))
spin = []
for prev, cur in zip(sp, sp[1:]):
    r0, r1 = float(prev["RPM"]), float(cur["RPM"])
    spin.append((r0, r1, 0.5 * (r0 + r1), float(cur["GPPP"])))
with open(os.path.join(out, "spinup.csv"), "w") as f:
    f.write("rpm_start,rpm_end,rpm_mid,gppp_in\n")
    for s in spin:
        f.write(",".join(f"{v:.6e}" for v in s) + "\n")

# Peaks.
def peak(seq, key):
    return max(seq, key=key)
ps_f = peak(fine, lambda r: float(r["gppp_predicted_in"]))
pc_f = peak(fine, lambda r: float(r["gppp_predicted_continuous_in"]))
k_p = peak(table, lambda t: t[3])
a_p = peak(table, lambda t: t[4])
s_p = peak(spin, lambda s: s[3])
peaks = [
    ("linear sampled (1 rpm grid)", float(ps_f["rpm"]), float(ps_f["gppp_predicted_in"]),
     float(ps_f["axial_a_sampled"])),
    ("linear continuous (1 rpm grid)", float(pc_f["rpm"]), float(pc_f["gppp_predicted_continuous_in"]),
     float(pc_f["axial_a_continuous"])),
    ("nonlinear RK4 x4 (constant-speed points)", k_p[0], k_p[3], ""),
    ("nonlinear AB2 (constant-speed points)", a_p[0], a_p[4], ""),
    (f"listing spin-up AB2 (interval {s_p[0]:.1f}-{s_p[1]:.1f} rpm)", s_p[2], s_p[3], ""),
]
with open(os.path.join(out, "peaks.csv"), "w") as f:
    f.write("source,rpm,gppp_in,axial_transmissibility\n")
    for name, r, g, t in peaks:
        f.write(f"{name},{r:.1f},{g:.6e},{t if t == '' else f'{t:.5f}'}\n")

print("\nPeaks:")
for name, r, g, t in peaks:
    print(f"  {name:55s} {r:7.1f} rpm  GPPP {g*1e3:7.3f} mil" + ("" if t == "" else f"  |GAA|/WAL {t:.4f}"))
print("\nrpm | pred sampled | pred cont. | RK4 | AB2 | RK4 vs sampled | AB2 vs sampled | AB2 vs RK4 | AB2 vs cont.  (GPPP in mil)")
for t in table:
    print(f"{t[0]:4d} | {t[1]*1e3:7.3f} | {t[2]*1e3:7.3f} | {t[3]*1e3:7.3f} | {t[4]*1e3:7.3f} | "
          f"{100*t[5]:+6.2f}% | {100*t[7]:+6.2f}% | {100*t[8]:+6.2f}% | {100*t[9]:+6.2f}%")
e = [abs(t[5]) for t in table]
k4, _ = last_two(os.path.join(out, "const_rk4_560.csv"))
k16, _ = last_two(os.path.join(out, "const_rk4x16_560.csv"))
print(f"\nRK4 step check at 560 rpm: x4 {k4:.9e} in, x16 {k16:.9e} in, rel. diff {abs(k4-k16)/k16:.1e}")
print(f"max |RK4 - sampled|/sampled = {100*max(e):.2f}% ; mean {100*sum(e)/len(e):.2f}%")
PY

# 5. Plot.
(cd "$here" && gnuplot plot.gp)
echo "wrote comparison.csv, transmissibility.png and out/ next to run.sh"
