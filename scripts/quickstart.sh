#!/usr/bin/env bash
# The README's two commands:
#   bash scripts/quickstart.sh analyse   install, build (Release), print the analysis table
#   bash scripts/quickstart.sh test      install, build, run the whole test suite
# Safe to rerun: packages already present are skipped, builds are incremental.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:-}"
jobs="$(nproc 2>/dev/null || echo 2)"

case "$mode" in
  analyse|test) ;;
  *) echo "usage: bash scripts/quickstart.sh analyse|test" >&2; exit 2 ;;
esac

bash "$here/scripts/install-deps.sh"

build="$here/build"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$jobs"

if [ "$mode" = analyse ]; then
  "$build/tools/stsp" analyse --preset all
  exit 0
fi

# The default suite excludes tests labelled "long" (opt-in: ctest -L long).
ctest --test-dir "$build" -LE long --output-on-failure -j "$jobs"

# The same suite under AddressSanitizer + UndefinedBehaviorSanitizer, unless
# switched off (STSP_SANITIZE_TESTS=0) for a quicker local run.
if [ "${STSP_SANITIZE_TESTS:-1}" != 0 ]; then
  asan="$here/build-asan"
  cmake -S "$here" -B "$asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTSP_SANITIZE=ON \
        -DSTSP_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$asan" -j "$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$asan" -LE long --output-on-failure -j "$jobs"
fi
