#!/usr/bin/env bash
# Builds the libFuzzer targets of the readers with clang (tests/fuzz) in
# build-fuzz/ and runs each for a bounded time (ctest -L fuzz; the seconds per
# target: STSP_FUZZ_SECONDS, default 20). Exit status 0: no crash, leak or
# sanitizer finding; a finding is left as build-fuzz/tests/fuzz/crash-*.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (scripts/install-deps.sh)" >&2; exit 2; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
# -O1 with line tables (libFuzzer's usual choice): symbolised reports, and a
# sanitized library that builds faster than at -O2 -g.
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1" \
  -DCMAKE_C_COMPILER=clang -DSTSP_FUZZ=ON -DSTSP_BUILD_BENCHMARKS=OFF -DSTSP_BUILD_PYTHON=OFF \
  -DSTSP_FUZZ_SECONDS="${STSP_FUZZ_SECONDS:-20}" "${launcher[@]}" >/dev/null
cmake --build build-fuzz -j"${JOBS:-2}" --target fuzz_presets fuzz_maze fuzz_scan_file fuzz_robot_state
ctest --test-dir build-fuzz -L fuzz --output-on-failure
