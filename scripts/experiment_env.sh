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
# gnuplot in a UTF-8 locale whatever the caller's (in the POSIX locale it cannot convert the
# degree sign and warns); C.UTF-8 is part of Debian's libc.
export LC_ALL=C.UTF-8
