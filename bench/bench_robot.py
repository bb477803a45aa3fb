#!/usr/bin/python3
"""Real-time factors of the robot (simulated seconds per CPU second, one
core) from bench_robot: the closed loop on open ground (C1) and in the maze
(chaos-U4), each next to its in-process baseline: the same world driven by
the slider forces the loop applied, recorded before the timing, network and
sensors off, which is the loop's physics bit for bit. There is no SciPy
counterpart of a rigid-body engine, so the baseline is ODE itself; "loop /
physics cost" is what the network, the sensors and the bookkeeping add.

usage: bench/bench_robot.py [BUILD_DIR]
"""
import sys

import bench_common as bc  # first: it selects Debian's Python

WORLDS = [("OpenGround", "BM_OpenGroundC1", "open ground, C1"),
          ("Maze", "BM_MazeChaosU4", "maze (`data/maze.txt`), chaos-U4")]


def measure(build, quick=False):
    res = bc.gbench(build, "bench_robot", ".", repetitions=1 if quick else 3)
    rows, checks = [], []
    for env, loop_name, label in WORLDS:
        loop, plain = res[loop_name], res[f"BM_{env}Replay"]
        # One iteration simulates 10 s: the real-time factor is 10 s over
        # the least CPU time of the repetitions.
        rows.append({"work": f"robot, {label}, 10 s simulated",
                     "toolkit": f"closed loop, {10.0 / loop['cpu_s']:.0f}× real time",
                     "cpu_s": loop["cpu_s"], "wall_s": loop["wall_s"],
                     "baseline": f"its physics (forces replayed), {10.0 / plain['cpu_s']:.0f}× real time",
                     "baseline_cpu_s": plain["cpu_s"],
                     "baseline_wall_s": plain["wall_s"], "ratio": plain["cpu_s"] / loop["cpu_s"],
                     "realtime_factor": 10.0 / loop["cpu_s"],
                     "baseline_realtime_factor": 10.0 / plain["cpu_s"]})
        checks.append(f"{label}: closed loop {10.0 / loop['cpu_s']:.0f}x real time, physics "
                      f"alone (forces replayed) {10.0 / plain['cpu_s']:.0f}x; the loop costs "
                      f"{loop['cpu_s'] / plain['cpu_s']:.2f} times the physics "
                      f"({100 * (loop['cpu_s'] / plain['cpu_s'] - 1):+.0f} %)")
    ly, loop = res["BM_OpenGroundC1Lyapunov"], res["BM_OpenGroundC1"]
    rows.append({"work": "robot, open ground, C1, 10 s simulated, with `--lyapunov`",
                 "toolkit": f"closed loop + Lyapunov, {10.0 / ly['cpu_s']:.0f}× real time",
                 "cpu_s": ly["cpu_s"], "wall_s": ly["wall_s"],
                 "baseline": f"closed loop alone, {10.0 / loop['cpu_s']:.0f}× real time",
                 "baseline_cpu_s": loop["cpu_s"], "baseline_wall_s": loop["wall_s"],
                 "ratio": loop["cpu_s"] / ly["cpu_s"]})
    checks.append(f"open ground, C1: the closed-loop Lyapunov exponent costs "
                  f"{ly['cpu_s'] / loop['cpu_s']:.2f} times the plain run")
    return {"rows": rows, "checks": checks}


def main():
    r = measure(bc.build_dir(sys.argv[1] if len(sys.argv) > 1 else None))
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
