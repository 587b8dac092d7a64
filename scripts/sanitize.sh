#!/usr/bin/env bash
# Builds the whole suite with GCC's AddressSanitizer and UndefinedBehaviorSanitizer in its own
# build directory (build-sanitize beside build), RelWithDebInfo, and runs ctest there. Any
# sanitizer report aborts the process that made it (abort_on_error, -fno-sanitize-recover=all),
# so the test that ran it fails. Leaks inside Open MPI's own libraries are suppressed
# (scripts/lsan.supp); amcd's never are.
#   bash scripts/sanitize.sh [extra ctest arguments, e.g. -R fuzz]
# Left out: the benchmarks, the Python module (AMCD_BUILD_PYTHON/BENCHMARKS=OFF) and the
# package test with Clang (package.consumer_clang: it would mix Clang's sanitizer runtime
# with GCC's instrumented libraries). The GCC package test builds its consumer with the same
# flags. Debian's python3 is not built with ASan, so an ASan-built module only loads with
# libasan preloaded, and the interpreter's own memory at exit would be reported as leaks;
# by hand, with a build configured like this one but -DAMCD_BUILD_PYTHON=ON (DIR):
#   LD_PRELOAD="$(g++ -print-file-name=libasan.so) $(g++ -print-file-name=libubsan.so)" \
#   ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 PYTHONPATH=DIR/python \
#   AMCD_BINARY=build-sanitize/apps/amcd AMCD_TEST_DATA_DIR=tests/data \
#   /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests
# runs the Python tests under ASan+UBSan without leak checking.
# Environment: JOBS (build and test jobs; default nproc), AMCD_SANITIZE_BUILD (build dir).
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${AMCD_SANITIZE_BUILD:-$top/build-sanitize}"
jobs="${JOBS:-$(nproc)}"

flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# Through the environment so that CMake projects configured by the tests (the package
# consumer) are built the same way.
export CXX="${CXX:-g++}" CXXFLAGS="$flags" LDFLAGS="-fsanitize=address,undefined"

# fast_unwind_on_malloc=0 and Open MPI keeping its plug-ins loaded after MPI_Finalize let leak
# stacks resolve to Open MPI's libraries, so the suppressions can match them.
export OMPI_MCA_mca_base_component_disable_dlclose=1
# Every report also goes to a file under $reports (log_path, one file per reporting process),
# so a report from a child process whose test passes anyway (a test expecting a failure
# status) still fails this script.
reports="$build/sanitizer-reports"
export ASAN_OPTIONS="abort_on_error=1:halt_on_error=1:detect_leaks=1:fast_unwind_on_malloc=0:strict_string_checks=1:check_initialization_order=1:detect_invalid_pointer_pairs=0:log_path=$reports/asan"
export UBSAN_OPTIONS="abort_on_error=1:halt_on_error=1:print_stacktrace=1:log_path=$reports/ubsan"
export LSAN_OPTIONS="suppressions=$top/scripts/lsan.supp:print_suppressions=0"
# The hostile-input tests bound each amcd run (20 s) to catch hangs; under ASan one amcd
# sweep spends about 15 s in the leak check at exit (more on a loaded machine), so the bound
# is raised here. A true hang still fails, after 300 s.
export AMCD_TEST_HANG_SECONDS="${AMCD_TEST_HANG_SECONDS:-300}"

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$CXX" \
  "${launcher[@]}" -DAMCD_BUILD_PYTHON=OFF -DAMCD_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j"$jobs"

rm -rf "$reports"
mkdir -p "$reports"
log="$build/sanitize-ctest.log"
start=$(date +%s)
set +e
ctest --test-dir "$build" -j"$jobs" --output-on-failure -E '^package\.consumer_clang$' "$@" 2>&1 | tee "$log"
ctest_status=${PIPESTATUS[0]}
set -e
minutes=$(( ($(date +%s) - start + 59) / 60 ))

# The result: every test passed (ctest's status and its count line) and no sanitizer report.
shopt -s nullglob
report_files=("$reports"/*)
for f in "${report_files[@]}"; do
  echo "=== sanitizer report $f"
  head -n 60 "$f"
done
counts=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1)
if [[ $ctest_status -eq 0 && ${#report_files[@]} -eq 0 && -n $counts ]]; then
  echo "sanitize.sh: PASS: $counts, 0 sanitizer reports, ctest took ${minutes} min"
  exit 0
fi
echo "sanitize.sh: FAIL: ${counts:-ctest gave no result line} (ctest status $ctest_status), ${#report_files[@]} sanitizer report(s) in $reports, ctest took ${minutes} min"
exit 1
