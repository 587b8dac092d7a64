#!/usr/bin/env bash
# Set up, build, and run the whole test suite (GoogleTest through CTest).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$top/scripts/setup.sh"
ctest --test-dir "$top/build" -j"$(nproc)" --output-on-failure
