#!/usr/bin/python3
"""The C1 rotating wave's z0 branch by collocation (bench_continuation): down
to its Hopf end and up through its fold of cycles to period 20, every
special point located, with the symmetry-reduced adaptive mesh (default)
and with the whole period on a fixed mesh of 100 intervals (AUTO's NTST
100). There is no AUTO-07p in Debian to run beside it; the times AUTO-07p
needs for the same branches on this kind of machine (2.4 s down, 1.75 s up,
NTST 100) are quoted in the checks as a reference, not measured here.

usage: /usr/bin/python3 bench/continuation_bench.py BUILD_DIR
"""
import sys

import bench_common as bc  # first: it selects Debian's Python

CASES = [
    ("down_to_hopf", "z0 down to the Hopf end", "1/3 of the period, adaptive mesh (default)"),
    ("up_to_period_20", "z0 up to period 20", "1/3 of the period, adaptive mesh (default)"),
    ("down_full_ntst100", "z0 down to the Hopf end", "whole period, 100 intervals"),
]
AUTO_S = {"down": 2.4, "up": 1.75}


def measure(build, quick=False):
    # The whole period on a fixed mesh of 100 intervals does not reach period
    # 20 going up (its multipliers stop being resolved near period 13), so
    # that case is not timed.
    res = bc.gbench(build, "bench_continuation", "BM_C1Branch/(down_to_hopf|up_to_period_20|down_full)",
                    repetitions=1 if quick else 3)
    rows, checks = [], []
    for case, work, how in CASES:
        r = res[f"BM_C1Branch/{case}"]
        rows.append({"work": f"C1 cycle branch, {work}", "toolkit": f"collocation, {how}",
                     "cpu_s": r["cpu_s"], "wall_s": r["wall_s"], "baseline": None,
                     "baseline_cpu_s": None, "baseline_wall_s": None, "ratio": None,
                     "steps": r.get("steps"), "special": r.get("special"),
                     "end_z0": r.get("end_z0")})
        auto = AUTO_S["down" if case.startswith("down") else "up"]
        checks.append(f"C1 branch {case}: {r['cpu_s']:.3g} s CPU, {r.get('steps', 0):.0f} steps, "
                      f"{r.get('special', 0):.0f} special and end points, ends at z0 = "
                      f"{r.get('end_z0', float('nan')):.10g}; AUTO-07p's reported "
                      f"{auto} s for this branch would be {auto / r['cpu_s']:.1f} times as long "
                      f"(not run here)")
    return {"rows": rows, "checks": checks}


def main():
    r = measure(bc.build_dir(sys.argv[1] if len(sys.argv) > 1 else None))
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
