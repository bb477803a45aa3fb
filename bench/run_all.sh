#!/bin/sh
# Every benchmark of docs/benchmarks.md in one run, each beside its baseline:
# one table (with the load average before and after) on standard output,
# BUILD_DIR/bench/results.json, and the generated section of
# docs/benchmarks.md with docs/figures/network_scaling.png rewritten from it.
# Its duration is printed with the table. Debian's Python is used whatever
# python3 comes first on the PATH (its numpy and scipy are the baselines').
#
# usage: bench/run_all.sh BUILD_DIR [--quick] [--no-docs] [--only SECTION,...] [--json FILE]
set -eu
if [ $# -lt 1 ]; then
  echo "usage: bench/run_all.sh BUILD_DIR [--quick] [--no-docs] [--only SECTION,...] [--json FILE]" >&2
  exit 2
fi
if [ ! -x /usr/bin/python3 ]; then
  echo "bench: /usr/bin/python3 is missing: apt-get install python3 python3-numpy python3-scipy python3-matplotlib" >&2
  exit 2
fi
exec /usr/bin/python3 "$(dirname "$0")/run_all.py" "$@"
