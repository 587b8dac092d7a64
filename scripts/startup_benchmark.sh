#!/usr/bin/env bash
# Fixed start-up cost as a user meets it: the whole-process wall time (start to exit) of
# commands whose work is one tiny case, so each is an upper bound on when the first case
# starts. Medians of N runs (default 15), in ms.
# Usage: bash scripts/startup_benchmark.sh [runs] [path to amcd, default build/apps/amcd]
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-15}"
amcd="${2:-build/apps/amcd}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
printf '[case]\ndt = 0.001\nprint_interval = 0.01\nduration = 0.01\n\n[grid]\nkaa = [6000]\n' > "$work/one.toml"
printf 'dt = 0.001\nprint_interval = 0.01\nduration = 0.01\n' > "$work/case.toml"
python3 - "$runs" "$amcd" "$work" <<'PY'
import statistics, subprocess, sys, time, os
runs, amcd, work = int(sys.argv[1]), sys.argv[2], sys.argv[3]
def median_ms(args, clean=()):
    times = []
    for _ in range(runs):
        for f in clean:
            if os.path.exists(f): os.remove(f)
        start = time.perf_counter()
        subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
        times.append(time.perf_counter() - start)
    return 1000 * statistics.median(times)
out = os.path.join(work, "one.csv")
rows = [
    ("amcd --version (the process alone)", [amcd, "--version"], ()),
    ("amcd simulate, 0.01 s case", [amcd, "simulate", "--config", os.path.join(work, "case.toml"), "--report", "none"], ()),
    ("amcd sweep, one 0.01 s case", [amcd, "sweep", "--study", os.path.join(work, "one.toml"), "--out", out, "--no-plot", "--quiet"],
     (out, out + ".summary.json")),
    ("amcd tune, one evaluation of a 0.01 s case", [amcd, "tune", "--config", os.path.join(work, "case.toml"), "--tune", "kaa",
     "--max-evaluations", "1", "--quiet"], ()),
]
print(f"whole-process wall time, median of {runs} runs:")
for name, args, clean in rows:
    print(f"  {name:46s} {median_ms(args, clean):7.1f} ms")
PY
