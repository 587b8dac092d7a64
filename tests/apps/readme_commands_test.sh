#!/bin/bash
# Runs every `amcd ...` command of the README's fenced shell blocks (```sh), exactly as shown,
# in a fresh temporary directory, and fails if any of them fails. Also checks that the README
# documents the case-file key of every case option (`amcd simulate --help`, group Case).
#
#   bash tests/apps/readme_commands_test.sh AMCD_BINARY README.md
#
# - A command is a line of a ```sh block that starts with `amcd ` (a trailing `\` continues it
#   on the next line). Commands run in README order, so a later one may read an earlier one's
#   files.
# - A ```toml block whose first line is a comment naming a file (`# study.toml: ...`) is
#   written to that file first, so commands can use the README's own example files.
# - SHORTEN: literal substitutions that make a long example short (only for examples that take
#   more than a few seconds as written). The command is still run with every other option as shown.
# - PENDING_MERGE: commands that need another branch's change (named) to run; until it is
#   merged a failure is reported but does not fail the test; once it passes the test says so,
#   and the entry should be removed.
set -u
amcd_binary=$(realpath "$1")
readme=$(realpath "$2")

SHORTEN=(
  "--max-evaluations 200|--max-evaluations 6"
)
PENDING_MERGE=()

work=$(mktemp -d "${TMPDIR:-/tmp}/amcd_readme.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin"
ln -s "$amcd_binary" "$work/bin/amcd"
export PATH="$work/bin:$PATH"
cd "$work" || exit 1

# The README's example files.
awk -v dir="$work" '
  /^```toml/ { inblock = 1; file = ""; first = 1; next }
  /^```/ { inblock = 0; file = ""; next }
  inblock && first { first = 0; if (match($0, /^# *[A-Za-z0-9_.-]+\.toml/)) { file = substr($0, RSTART, RLENGTH); sub(/^# */, "", file) } }
  inblock && file != "" { print > (dir "/" file) }
' "$readme"

# The commands.
mapfile -t commands < <(awk '
  /^```sh/ { inblock = 1; next }
  /^```/ { inblock = 0; next }
  inblock {
    line = $0
    if (pending != "") { sub(/^ +/, "", line); pending = pending " " line }
    else if (line ~ /^amcd /) pending = line
    else next
    if (pending ~ /\\$/) { sub(/ *\\$/, "", pending); next }
    print pending; pending = ""
  }
' "$readme")

if [ "${#commands[@]}" -lt 5 ]; then
  echo "FAIL: only ${#commands[@]} amcd commands found in the README's sh blocks"
  exit 1
fi

failures=0
for command in "${commands[@]}"; do
  shown=$command
  run=${command%%  #*}  # a trailing comment (two spaces, #) is not part of the command
  run=${run%"${run##*[![:space:]]}"}  # trailing blanks
  pending=0
  for p in "${PENDING_MERGE[@]}"; do [ "$run" = "$p" ] && pending=1; done
  for rule in "${SHORTEN[@]}"; do run=${run//"${rule%%|*}"/"${rule#*|}"}; done
  bash -c "$run" >"$work/last.out" 2>"$work/last.err" </dev/null
  status=$?
  if [ $status -eq 0 ]; then
    if [ $pending -eq 1 ]; then echo "ok (pending entry no longer needed: remove it): $shown"; else echo "ok: $shown"; fi
  elif [ $pending -eq 1 ]; then
    echo "PENDING MERGE (exit $status, not counted): $shown"
    sed 's/^/    /' "$work/last.err" | head -5
  else
    echo "FAIL (exit $status): $shown"
    [ "$run" != "$command" ] && echo "    run as: $run"
    sed 's/^/    /' "$work/last.err" | tail -20
    failures=$((failures + 1))
  fi
done

# Every case option's case-file key (its long name with underscores) is in the README.
case_options=$("$amcd_binary" simulate --help | awk '/^Case:/ { inside = 1; next } /^[A-Z][A-Za-z]*:/ { inside = 0 } inside' |
  grep -o -- '^ *--[a-z0-9-]*' | sed 's/^ *--//' | grep -v '^config$')
missing=0
for option in $case_options; do
  key=${option//-/_}
  if ! grep -q -- "| \`$key\` |" "$readme"; then
    echo "FAIL: the README's case-file keys table has no row for \`$key\` (--$option)"
    missing=$((missing + 1))
  fi
done
[ -n "$case_options" ] || { echo "FAIL: no case options found in amcd simulate --help"; missing=1; }

echo "${#commands[@]} README commands, $failures failed; $(echo "$case_options" | wc -w) case keys checked, $missing missing"
[ $failures -eq 0 ] && [ $missing -eq 0 ]
