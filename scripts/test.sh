#!/usr/bin/env bash
# Set up, build, and run the whole test suite (GoogleTest through CTest).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Test-only packages (run.sh does not need them): GNU Octave and its control package, the real
# client that loads `amcd linearize --matlab` (tests/apps/linearize_octave_test.cpp), and Doxygen,
# which builds the C++ API reference the test docs.api checks for warnings.
"$top/scripts/setup.sh" octave octave-control doxygen
ctest --test-dir "$top/build" -j"$(nproc)" --output-on-failure
