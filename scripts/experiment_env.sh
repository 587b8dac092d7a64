# Sourced by experiments/*/run.sh once they have set `here` (the script's folder): sets `root`
# and `amcd`, builds amcd with scripts/setup.sh if it is missing, and checks python3 and gnuplot.
root="$here/../.."
amcd="$root/build/apps/amcd"

if [[ ! -x "$amcd" ]]; then
    echo "run.sh: $amcd is missing; building it with scripts/setup.sh" >&2
    bash "$root/scripts/setup.sh"
fi
command -v python3 >/dev/null || { echo "run.sh: python3 is required" >&2; exit 1; }
command -v gnuplot >/dev/null || { echo "run.sh: gnuplot is required" >&2; exit 1; }
