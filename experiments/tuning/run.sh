#!/usr/bin/env bash
# Tuning studies with `amcd tune` (NLopt direct-l global search + bobyqa polish; every candidate
# is checked by the linear models and run in the nonlinear simulation).
#   (a) gains:        axial KAA, KAR for the least GPRMS over the spin-up through the critical
#                     speed (default case: dt 0.0005 s, 0 -> 1000 rpm, axial warp 0.005 in);
#                     then an independent `amcd simulate` check and the linear margins at 560 rpm.
#   (b) setpoint:     a common set point for the least mean supply current CRBAR, no driver
#                     saturation, on the golden g3 case (axial warp 0.01 in);
#       setpoint3:    the same with one set point per station (A, B, C).
#   (c) setpoint_w005: the same objective with a common set point on the default warp 0.005 in.
#   (d) gains_wide:   (a) again with the KAR upper bound raised from 120 to 400 A*s/ft, to see
#                     what the default bound costs and what limits the design next.
# Plus: a set-point scan with `amcd simulate` (check of (b), (c)), the zero-power gap (set point
# at which the equilibrium currents vanish) from `amcd linearize`, and the summary tables.
# Usage (from anywhere): bash experiments/tuning/run.sh
# Writes, next to this script: out/*.json, out/*_history.csv, out/*_intervals.csv, out/*.txt,
# results.csv, results.md, gains_check.csv, margins.csv, setpoint_scan.csv, zero_power.csv,
# gains.png, setpoint.png, setpoint3.png, setpoint_w005.png, gains_wide.png, history.png,
# setpoint_scan.png.
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
# root, amcd (built if missing), python3 and gnuplot checked:
source "$here/../../scripts/experiment_env.sh"

out="$here/out"
mkdir -p "$out"
cd "$here"
start=$SECONDS

# One tune at a time (the machine has 2 cores; amcd tune uses both). Exit status 3 (no feasible
# candidate / touchdown) is recorded, not fatal; other failures stop the script.
echo "study,exit_status,wall_seconds" > "$out/runs.csv"
tune_study() {
    local name="$1"; shift
    local t0=$SECONDS rc=0
    echo "== tune $name: $*"
    # direct-l+bobyqa, one candidate at a time with the library's sin/cos: the default before
    # the batched search was added, pinned so the study keeps the algorithm its README describes.
    "$amcd" tune "$@" --algorithm direct-l+bobyqa --search-trig library --seed 1 --json "$out/$name.json" --csv "$out/${name}_history.csv" \
        --intervals "$out/${name}_intervals.csv" --plot "$here/$name.png" \
        > "$out/$name.txt" 2> "$out/$name.log" || rc=$?
    cat "$out/$name.txt"
    echo "$name,$rc,$((SECONDS - t0))" >> "$out/runs.csv"
    if [[ $rc -ne 0 && $rc -ne 3 ]]; then
        echo "run.sh: amcd tune $name failed with exit status $rc (see out/$name.log)" >&2
        exit "$rc"
    fi
}

# ---------------------------------------------------------------------------------------------
# (a) axial gains, least GPRMS through the critical speed (default case)
tune_study gains --tune kaa,kar --objective gprms --max-evaluations 200

read -r kaa kar < <(python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))["tuned"]; print(repr(t["kaa"]), repr(t["kar"]))' "$out/gains.json")
echo "== independent check: simulate --kaa $kaa --kar $kar"
"$amcd" simulate --report none --csv "$out/listing_check.csv"
"$amcd" simulate --kaa "$kaa" --kar "$kar" --report none --csv "$out/gains_check.csv"

check_ok=1
python3 - "$out" "$here/gains_check.csv" <<'EOF' || check_ok=0
import csv, json, os, sys
out, dest = sys.argv[1:]
def table(path):
    with open(path) as f:
        return [r for r in csv.DictReader(l for l in f if not l.startswith("#")) if float(r["TIME"]) > 0]
def metrics(rows):
    return {"gprms": max(float(r["GPRMS"]) for r in rows),
            "gppp": max(float(r["GPPP"]) for r in rows),
            "crbar": sum(float(r["CRBAR"]) for r in rows) / len(rows),
            "cru": max(float(r["CRU"]) for r in rows),
            "saturation_pct": sum(float(r["CNG"]) + float(r["CPS"]) for r in rows) / len(rows)}
listing = metrics(table(os.path.join(out, "listing_check.csv")))
check = metrics(table(os.path.join(out, "gains_check.csv")))
j = json.load(open(os.path.join(out, "gains.json")))
rep_t, rep_b = j["metrics"]["tuned"], j["metrics"]["baseline"]
ok = True
with open(dest, "w") as f:
    f.write("metric,listing_simulate,listing_reported_by_tune,tuned_simulate,tuned_reported_by_tune,"
            "ratio_tuned_to_listing,rel_diff_simulate_vs_reported,requirement,pass\n")
    for k in ["gprms", "gppp", "saturation_pct", "crbar", "cru"]:
        ratio = check[k] / listing[k] if listing[k] else None
        denom = abs(rep_t[k]) if rep_t[k] else 1.0
        rel = abs(check[k] - rep_t[k]) / denom
        req, passed = "rel_diff <= 0.01", rel <= 0.01
        if k == "gprms":
            req, passed = "ratio <= 0.6 and rel_diff <= 0.01", ratio is not None and ratio <= 0.6 and rel <= 0.01
        ok &= passed
        f.write(f"{k},{listing[k]:.6g},{rep_b[k]:.6g},{check[k]:.6g},{rep_t[k]:.6g},"
                f"{'' if ratio is None else f'{ratio:.4f}'},{rel:.2e},{req},{'yes' if passed else 'NO'}\n")
print(open(dest).read(), end="")
sys.exit(0 if ok else 1)
EOF

# Linear sensitivity and margins at 560 rpm (near the critical speed) of the listing's and the
# tuned gains (sampled-data loop, the hardware).
"$amcd" linearize --rpm 560 > "$out/linearize_listing_560.txt" --json "$out/linearize_listing_560.json"
"$amcd" linearize --rpm 560 --kaa "$kaa" --kar "$kar" > "$out/linearize_gains_560.txt" --json "$out/linearize_gains_560.json"

# ---------------------------------------------------------------------------------------------
# (b) set points, least CRBAR without saturation, golden g3 conditions (axial warp 0.01 in).
# First confirm that the listing's set point saturates the driver / approaches the supply limit.
"$amcd" simulate --axial-warp 0.01 --report none --csv "$out/setpoint_precheck.csv"
python3 - "$out/setpoint_precheck.csv" <<'EOF'
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")) if float(r["TIME"]) > 0]
sat = [r for r in rows if float(r["CNG"]) + float(r["CPS"]) > 0]
cru = max(rows, key=lambda r: float(r["CRU"]))
print(f"== precheck, axial warp 0.01 in, listing set point 0.025 in: driver at its limit in "
      f"{len(sat)} of {len(rows)} intervals (RPM {float(sat[0]['RPM']):.0f}..{float(sat[-1]['RPM']):.0f}) "
      f"mean {sum(float(r['CNG']) + float(r['CPS']) for r in rows) / len(rows):.3f} %; "
      f"largest CRU {float(cru['CRU']):.3f} A at RPM {float(cru['RPM']):.0f} (CRLIM 30 A)" if sat else
      "== precheck: NO saturation at warp 0.01 in (unexpected)")
EOF
tune_study setpoint  --axial-warp 0.01 --tune set-point --objective crbar --no-saturation --max-evaluations 60
tune_study setpoint3 --axial-warp 0.01 --tune set-point-a,set-point-b,set-point-c --objective crbar --no-saturation --max-evaluations 120
# (c) the same objective on the default case (axial warp 0.005 in)
tune_study setpoint_w005 --tune set-point --objective crbar --no-saturation --max-evaluations 60
# (d) (a) with a wider KAR bound
tune_study gains_wide --tune kaa,kar --objective gprms --bounds kar=5:400 --max-evaluations 200
read -r kaaw karw < <(python3 -c 'import json,sys; t=json.load(open(sys.argv[1]))["tuned"]; print(repr(t["kaa"]), repr(t["kar"]))' "$out/gains_wide.json")
"$amcd" linearize --rpm 560 --kaa "$kaaw" --kar "$karw" > "$out/linearize_gains_wide_560.txt" --json "$out/linearize_gains_wide_560.json"

# Set-point studies: linearize at each tuned set point (equilibrium gap X30, currents, margins).
for s in setpoint setpoint3 setpoint_w005; do
    read -r spa spb spc warp < <(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); t=j["tuned"]; print(repr(t["set_point_a"]), repr(t["set_point_b"]), repr(t["set_point_c"]), sys.argv[2])' \
        "$out/$s.json" "$([[ $s == setpoint_w005 ]] && echo 0.005 || echo 0.01)")
    "$amcd" linearize --rpm 560 --axial-warp "$warp" --set-point-a "$spa" --set-point-b "$spb" --set-point-c "$spc" \
        > "$out/linearize_${s}_560.txt" --json "$out/linearize_${s}_560.json"
done

# ---------------------------------------------------------------------------------------------
# Zero-power gap: the set point at which the equilibrium currents vanish (X30 = set point, the
# permanent-magnet bias alone carries the weight); bisection on `amcd linearize`.
python3 - "$amcd" "$here/zero_power.csv" <<'EOF'
import json, os, subprocess, sys, tempfile
amcd, dest = sys.argv[1:]
def op(sp):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "l.json")
        subprocess.run([amcd, "linearize", "--rpm", "0", "--set-point", repr(sp), "--json", path],
                       check=True, stdout=subprocess.DEVNULL)
        o = json.load(open(path))["operating_point"]
    return o["currents_a"][0], o["equilibrium_gap_in"][0]
lo, hi = 0.035, 0.05          # current > 0 at lo, < 0 at hi (checked)
ilo, ihi = op(lo)[0], op(hi)[0]
assert ilo > 0 > ihi, (ilo, ihi)
for _ in range(40):
    mid = 0.5 * (lo + hi)
    if op(mid)[0] > 0: lo = mid
    else: hi = mid
sp = 0.5 * (lo + hi)
i, x30 = op(sp)
with open(dest, "w") as f:
    f.write("quantity,value\n")
    f.write(f"zero_power_set_point_in,{sp:.7f}\nequilibrium_gap_X30_in,{x30:.7f}\nequilibrium_current_A,{i:.3e}\n")
print(f"== zero-power gap: set point {sp:.6f} in, X30 {x30:.6f} in, current {i:.2e} A")
EOF

# Set-point scan (independent check of (b) and (c)): CRBAR, saturation, CRU versus a common set point.
echo "== set-point scan (simulate)"
echo "axial_warp_in,set_point_in,exit_status,x30_in,gprms_in,gppp_in,saturation_pct,crbar_a,cru_a" > "$here/setpoint_scan.csv"
for warp in 0.01 0.005; do
    for sp in $(python3 -c 'print(" ".join([f"{0.019 + 0.002*i:.4f}" for i in range(10)] + [f"{0.038 + 0.0005*i:.4f}" for i in range(31)]))'); do
        rc=0
        rm -f "$out/scan.csv"
        "$amcd" simulate --axial-warp "$warp" --set-point "$sp" --report none --csv "$out/scan.csv" 2>/dev/null || rc=$?
        python3 - "$out/scan.csv" "$warp" "$sp" "$rc" >> "$here/setpoint_scan.csv" <<'EOF'
import csv, sys
path, warp, sp, rc = sys.argv[1:]
if rc not in ("0", "3"):            # no levitated equilibrium etc.: no table
    print(f"{warp},{sp},{rc},,,,,,"); sys.exit(0)
lines = open(path).read().splitlines()
x30 = next((l.split("=")[1].strip() for l in lines if l.startswith("# equilibrium")), "")
rows = [r for r in csv.DictReader(l for l in lines if not l.startswith("#")) if float(r["TIME"]) > 0]
g = lambda k: [float(r[k]) for r in rows]
sat = sum(a + b for a, b in zip(g("CNG"), g("CPS"))) / len(rows)
print(f"{warp},{sp},{rc},{float(x30):.6e},{max(g('GPRMS')):.6e},{max(g('GPPP')):.6e},{sat:.4f},"
      f"{sum(g('CRBAR')) / len(rows):.6f},{max(g('CRU')):.6f}")
EOF
    done
done
rm -f "$out/scan.csv"

# ---------------------------------------------------------------------------------------------
# Summary tables from the JSONs: results.csv, results.md, margins.csv.
python3 - "$here" <<'EOF'
import csv, json, os, sys
here = sys.argv[1]
out = os.path.join(here, "out")
runs = {r["study"]: r for r in csv.DictReader(open(os.path.join(out, "runs.csv")))}
studies = [
    ("gains", "(a) least GPRMS, default case (warp 0.005 in)", "kaa,kar"),
    ("setpoint", "(b) least CRBAR, no saturation, warp 0.01 in", "set-point"),
    ("setpoint3", "(b) least CRBAR, no saturation, warp 0.01 in", "set-point-a,b,c"),
    ("setpoint_w005", "(c) least CRBAR, no saturation, default case (warp 0.005 in)", "set-point"),
    ("gains_wide", "(d) least GPRMS, default case, KAR bound 400", "kaa,kar"),
]
cols = ["study", "question", "tuned_variables", "which", "kaa", "kar", "set_point_a", "set_point_b",
        "set_point_c", "gprms", "gppp", "saturation_pct", "crbar", "cru", "touchdown", "feasible",
        "infeasible_reason", "objective", "objective_ratio", "evaluations", "nonlinear_runs",
        "linear_rejections", "seconds", "wall_seconds", "exit_status", "worst_sensitivity_peak"]
rows = []
for name, q, tv in studies:
    j = json.load(open(os.path.join(out, name + ".json")))
    ob, ot = j["objective_value"]["baseline"], j["objective_value"]["tuned"]
    for which in ("baseline", "tuned"):
        v, m = j[which], j["metrics"][which]
        rows.append({"study": name, "question": q, "tuned_variables": tv, "which": which,
                     **{k: v[k] for k in ["kaa", "kar", "set_point_a", "set_point_b", "set_point_c"]},
                     **{k: m[k] for k in ["gprms", "gppp", "saturation_pct", "crbar", "cru", "touchdown"]},
                     "feasible": j["feasible"][which], "infeasible_reason": j["infeasible_reason"][which],
                     "objective": j["objective"], "objective_ratio": "" if which == "baseline" else ot / ob,
                     "evaluations": j["evaluations"], "nonlinear_runs": j["nonlinear_runs"],
                     "linear_rejections": j["linear_rejections"], "seconds": j["seconds"],
                     "wall_seconds": runs[name]["wall_seconds"], "exit_status": runs[name]["exit_status"],
                     "worst_sensitivity_peak": j["linear"][which]["worst_sensitivity_peak"]})
def fmt(v):
    if isinstance(v, bool): return "yes" if v else "no"
    if isinstance(v, float): return f"{v:.6g}"
    return str(v)
with open(os.path.join(here, "results.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(cols)
    for r in rows: w.writerow([fmt(r[c]) for c in cols])

md = ["| study | tuned | | KAA A/ft | KAR A*s/ft | SPA / SPB / SPC in | GPRMS in | GPPP in | sat. % | CRBAR A | CRU A | feasible | worst peak S |",
      "|---|---|---|---:|---:|---|---:|---:|---:|---:|---:|---|---:|"]
for r in rows:
    sp = " / ".join(f"{r[k]:.5f}" for k in ["set_point_a", "set_point_b", "set_point_c"])
    md.append(f"| {r['study']} | {r['tuned_variables']} | {r['which']} | {r['kaa']:.1f} | {r['kar']:.2f} | {sp} | "
              f"{r['gprms']:.4e} | {r['gppp']:.4e} | {r['saturation_pct']:.3f} | {r['crbar']:.3f} | {r['cru']:.3f} | "
              f"{fmt(r['feasible'])}{' (' + r['infeasible_reason'] + ')' if r['infeasible_reason'] else ''} | {r['worst_sensitivity_peak']:.3f} |")
md += ["", "| study | objective | tuned / baseline | evaluations | nonlinear runs | linear rejections | tune s | wall s | exit |",
       "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
for r in rows[1::2]:
    md.append(f"| {r['study']} | {r['objective']} | {r['objective_ratio']:.4f} | {r['evaluations']} | {r['nonlinear_runs']} | "
              f"{r['linear_rejections']} | {r['seconds']:.1f} | {r['wall_seconds']} | {r['exit_status']} |")
open(os.path.join(here, "results.md"), "w").write("\n".join(md) + "\n")

# margins.csv: sampled-loop sensitivity and margins at 560 rpm, axial loops
cases = [("listing", "linearize_listing_560"), ("gains", "linearize_gains_560"),
         ("gains_wide", "linearize_gains_wide_560"), ("setpoint", "linearize_setpoint_560"),
         ("setpoint3", "linearize_setpoint3_560"), ("setpoint_w005", "linearize_setpoint_w005_560")]
with open(os.path.join(here, "margins.csv"), "w") as f:
    f.write("case,loop,x30_in,current_a,peak_sensitivity,peak_db,peak_hz,iso_zone,gm_upper_db,gm_lower_db,"
            "phase_margin_deg,crossover_hz,axial_2rev_transmissibility\n")
    for case, base in cases:
        j = json.load(open(os.path.join(out, base + ".json")))
        op = j["operating_point"]
        for k, s in enumerate(j["sensitivity"]["sampled"]):
            if not s["loop"].startswith("axial"): continue
            n = lambda v, p="{:.4g}": "" if v is None else p.format(v)
            f.write(f"{case},{s['loop']},{op['equilibrium_gap_in'][k]:.6f},{op['currents_a'][k]:.4f},"
                    f"{n(s['peak_sensitivity'])},{n(s['peak_sensitivity_db'])},{n(s['peak_frequency_hz'])},{s['iso_zone']},"
                    f"{n(s['gain_margin_upper_db'])},{n(s['gain_margin_lower_db'])},{n(s['phase_margin_deg'])},"
                    f"{n(s['gain_crossover_hz'])},{n(j['transmissibility']['axial_2rev_sampled'][k])}\n")
print(open(os.path.join(here, "results.md")).read())
EOF

# ---------------------------------------------------------------------------------------------
# Figures: evaluation history of (a) and the set-point scan (pngcairo if available, else png).
term=png
if gnuplot -e "set terminal" 2>&1 | grep -q pngcairo; then term=pngcairo; fi
read -r zsp < <(python3 -c 'import csv,sys; print(next(r["value"] for r in csv.DictReader(open(sys.argv[1])) if r["quantity"]=="zero_power_set_point_in"))' "$here/zero_power.csv")
read -r sp01 sp005 < <(python3 -c 'import json,sys; print(*(json.load(open(p))["tuned"]["set_point_a"] for p in sys.argv[1:]))' "$out/setpoint.json" "$out/setpoint_w005.json")
read -r tkaa tkar bgprms tgprms < <(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); print(j["tuned"]["kaa"], j["tuned"]["kar"], j["metrics"]["baseline"]["gprms"], j["metrics"]["tuned"]["gprms"])' "$out/gains.json")
gnuplot -e "term='$term'; tkaa=$tkaa; tkar=$tkar; bgprms=$bgprms; tgprms=$tgprms" history.gp
gnuplot -e "term='$term'; zsp=$zsp; sp01=$sp01; sp005=$sp005" setpoint_scan.gp

echo
column -s, -t < "$here/gains_check.csv" 2>/dev/null || cat "$here/gains_check.csv"
echo
column -s, -t < "$here/margins.csv" 2>/dev/null || cat "$here/margins.csv"
echo
cat "$out/runs.csv"
echo "total $((SECONDS - start)) s; wrote results.csv, results.md, gains_check.csv, margins.csv, setpoint_scan.csv, zero_power.csv, *.png and out/ in $here"
if [[ $check_ok -ne 1 ]]; then
    echo "run.sh: the independent check of (a) FAILED (see gains_check.csv)" >&2
    exit 1
fi
