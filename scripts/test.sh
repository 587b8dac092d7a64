#!/usr/bin/env bash
# Set up, build, and run the whole test suite (GoogleTest through CTest).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Test-only packages (run.sh does not need them): GNU Octave and its control package, the real
# client that loads `amcd linearize --matlab` (tests/apps/linearize_octave_test.cpp).
test_packages=(octave octave-control)
missing=()
for p in "${test_packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "test: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi
"$top/scripts/setup.sh"
ctest --test-dir "$top/build" -j"$(nproc)" --output-on-failure
