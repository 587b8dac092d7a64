#!/bin/bash
# Runs every `amcd ...` command of the fenced shell blocks (```sh) of the README and of the
# manual (every *.md file under docs/), exactly as shown, in a fresh temporary directory, and
# fails if any of them fails. Also checks that the documentation names the case-file key of every
# case option (`amcd simulate --help`, group Case), and that every relative link of the README
# and the manual points to a file that exists (and, for a `#anchor` into a markdown file, to one
# of its headings).
#
#   bash tests/apps/readme_commands_test.sh AMCD_BINARY README.md [DOCS_DIR]
#
# DOCS_DIR defaults to the docs/ folder beside README.md.
# - The documentation is read as one text: README.md, then every *.md file under DOCS_DIR in
#   sorted order (LC_ALL=C, by path), so the order of the commands does not depend on the locale.
# - A command is a line of a ```sh block that starts with `amcd ` (a trailing `\` continues it
#   on the next line). Commands run in that order, so a later one may read an earlier one's
#   files.
# - A ```toml block whose first line is a comment naming a file (`# study.toml: ...`) is
#   written to that file first, so commands of any file can use the example files of any other
#   (a command of README.md may use a toml file of docs/guide/studies.md). Two blocks naming the
#   same file are an error.
# - SHORTEN: literal substitutions that make a long example short (only for examples that take
#   more than a few seconds as written). The command is still run with every other option as shown.
# - PENDING_MERGE: commands that need another branch's change (named) to run; until it is
#   merged a failure is reported but does not fail the test; once it passes the test says so,
#   and the entry should be removed.
set -u
amcd_binary=$(realpath "$1")
readme=$(realpath "$2")
docs_dir=$(realpath "${3:-$(dirname "$readme")/docs}")
if [ ! -d "$docs_dir" ]; then
  echo "FAIL: no docs folder $docs_dir"
  exit 1
fi
documents=("$readme")
mapfile -t -O 1 documents < <(find "$docs_dir" -type f -name '*.md' | LC_ALL=C sort)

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

# The whole documentation as one markdown text (a blank line between files).
documentation="$work/.documentation.md"
for document in "${documents[@]}"; do cat "$document"; echo; done >"$documentation"
echo "documentation: ${#documents[@]} files (README.md, then $((${#documents[@]} - 1)) under docs/)"

# The documentation's example files.
awk -v dir="$work" '
  /^```toml/ { inblock = 1; file = ""; first = 1; next }
  /^```/ { if (file != "") close(dir "/" file); inblock = 0; file = ""; next }
  inblock && first {
    first = 0
    if (match($0, /^# *[A-Za-z0-9_.-]+\.toml/)) {
      file = substr($0, RSTART, RLENGTH); sub(/^# */, "", file)
      if (seen[file]++) { print "FAIL: two toml blocks name " file; bad = 1; file = "" }
    }
  }
  inblock && file != "" { print > (dir "/" file) }
  END { exit bad }
' "$documentation" || exit 1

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
' "$documentation")

if [ "${#commands[@]}" -lt 5 ]; then
  echo "FAIL: only ${#commands[@]} amcd commands found in the documentation's sh blocks"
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

# Every case option's case-file key (its long name with underscores) is in the documentation
# (the table of docs/reference/case-keys.md).
case_options=$("$amcd_binary" simulate --help | awk '/^Case:/ { inside = 1; next } /^[A-Z][A-Za-z]*:/ { inside = 0 } inside' |
  grep -o -- '^ *--[a-z0-9-]*' | sed 's/^ *--//' | grep -v '^config$')
missing=0
for option in $case_options; do
  key=${option//-/_}
  if ! grep -q -- "| \`$key\` |" "$documentation"; then
    echo "FAIL: the documentation's case-file keys table has no row for \`$key\` (--$option)"
    missing=$((missing + 1))
  fi
done
[ -n "$case_options" ] || { echo "FAIL: no case options found in amcd simulate --help"; missing=1; }

# Every relative link of the README and the manual, [text](target) or ![alt](target) outside
# code blocks and code spans, points to a file or folder that exists; a `#anchor` into a
# markdown file (or into the same file) names one of its headings, by GitHub's rule (lower
# case, punctuation but - and _ removed, spaces to -, a repeated heading gets -1, -2, ...).
anchors_of() {  # the heading anchors of a markdown file, one a line
  awk '/^ *```/ { code = !code; next } !code && /^#+ / { sub(/^#+ +/, ""); sub(/ +#* *$/, ""); print }' "$1" |
    while IFS= read -r heading; do
      printf '%s\n' "$heading" | tr 'A-Z' 'a-z' | tr -d '!"#$%&'"'"'()*+,./:;<=>?@[\\]^`{|}~' | tr ' ' '-'
    done | awk '{ n = count[$0]++; print (n ? $0 "-" n : $0) }'
}
links=0
dead=0
for document in "${documents[@]}"; do
  shown_name=${document#"$(dirname "$readme")/"}
  while IFS=$'\t' read -r line target; do
    links=$((links + 1))
    case $target in http://* | https://* | mailto:*) continue ;; esac
    path=${target%%#*}
    anchor=
    [ "$path" != "$target" ] && anchor=${target#*#}
    if [ -z "$path" ]; then
      resolved=$document
    else
      resolved=$(dirname "$document")/$path
    fi
    if [ ! -e "$resolved" ]; then
      echo "FAIL: $shown_name:$line: dead link ($target): no such file"
      dead=$((dead + 1))
    elif [ -n "$anchor" ] && [ -f "$resolved" ] && [ "${resolved%.md}" != "$resolved" ] &&
      ! anchors_of "$resolved" | grep -qxF -- "$anchor"; then
      echo "FAIL: $shown_name:$line: dead link ($target): no heading with that anchor"
      dead=$((dead + 1))
    fi
  done < <(awk '
    /^ *```/ { code = !code; next }
    code { next }
    {
      text = $0
      gsub(/`[^`]*`/, "", text)
      while (match(text, /\]\([^)[:space:]]+\)/)) {
        printf "%d\t%s\n", FNR, substr(text, RSTART + 2, RLENGTH - 3)
        text = substr(text, RSTART + RLENGTH)
      }
    }' "$document")
done
[ $links -gt 0 ] || { echo "FAIL: no links found in the documentation"; dead=1; }

echo "${#commands[@]} documentation commands, $failures failed; $(echo "$case_options" | wc -w) case keys checked, $missing missing; $links links checked, $dead dead"
[ $failures -eq 0 ] && [ $missing -eq 0 ] && [ $dead -eq 0 ]
