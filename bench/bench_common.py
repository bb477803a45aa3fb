"""What every benchmark script in bench/ shares: Debian's Python (the one
with python3-numpy and python3-scipy), the runner of the Google Benchmark
targets, timers that give wall and CPU time, and the machine's state.

Import it before numpy: `import bench_common` re-executes the script under
/usr/bin/python3 when another python3 (pyenv, a virtualenv) came first on
the PATH, so `python3 bench/<script>.py` and `bench/<script>.py` both work.
"""
import json
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

DEBIAN_PYTHON = "/usr/bin/python3"


def _use_debian_python():
    if os.environ.get("STSP_BENCH_PYTHON") == "pinned" or not os.path.exists(DEBIAN_PYTHON):
        return
    if os.path.realpath(sys.executable) == os.path.realpath(DEBIAN_PYTHON):
        return
    os.environ["STSP_BENCH_PYTHON"] = "pinned"
    os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON] + sys.argv)


_use_debian_python()

try:
    import numpy  # noqa: F401
    import scipy  # noqa: F401
except ImportError as e:
    sys.exit(f"bench: {e}; install Debian's python3-numpy and python3-scipy "
             f"(scripts/install-deps.sh) and run with {DEBIAN_PYTHON}")

ROOT = Path(__file__).resolve().parents[1]


def build_dir(argv_value=None):
    """The build directory: the argument, else ROOT/build."""
    return Path(argv_value) if argv_value else ROOT / "build"


def seconds(value, unit):
    return value * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[unit]


def gbench(build, target, bench_filter, repetitions=3, min_time=None):
    """Runs a Google Benchmark target; returns {name: entry} where entry has
    the least wall and CPU time of the repetitions in seconds ("wall_s",
    "cpu_s": the least disturbed one on a shared machine) and the counters
    of the first."""
    cmd = [str(Path(build) / "bench" / target), "--benchmark_format=json",
           f"--benchmark_filter={bench_filter}", f"--benchmark_repetitions={repetitions}"]
    if min_time is not None:
        cmd.append(f"--benchmark_min_time={min_time}")
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    rows = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        # Without the run's settings ("/iterations:3", "/min_time:0.5").
        name = re.sub(r"/(iterations|min_time|repeats|threads):[^/]*", "", b["run_name"])
        if "error_occurred" in b and b["error_occurred"]:
            raise RuntimeError(f"{target} {name}: {b.get('error_message')}")
        wall = seconds(b["real_time"], b["time_unit"])
        cpu = seconds(b["cpu_time"], b["time_unit"])
        if name not in rows:
            rows[name] = dict(b, wall_s=wall, cpu_s=cpu)
        else:
            rows[name]["wall_s"] = min(rows[name]["wall_s"], wall)
            rows[name]["cpu_s"] = min(rows[name]["cpu_s"], cpu)
    return rows


def timed(fn, repetitions=1):
    """(result of the last call, least wall time, least CPU time) of fn() in seconds."""
    wall, cpu, result = float("inf"), float("inf"), None
    for _ in range(repetitions):
        w0, c0 = time.perf_counter(), time.process_time()
        result = fn()
        wall = min(wall, time.perf_counter() - w0)
        cpu = min(cpu, time.process_time() - c0)
    return result, wall, cpu


def run_timed(cmd, quiet=False):
    """Runs a command (output discarded, and its stderr too if quiet); its
    wall and CPU time (children's user + system) in seconds."""
    t0, r0 = time.perf_counter(), os.times()
    subprocess.run([str(c) for c in cmd], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL if quiet else None)
    r1 = os.times()
    return time.perf_counter() - t0, (r1.children_user - r0.children_user) + (
        r1.children_system - r0.children_system)


def machine():
    """What the figures were measured on."""
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                           capture_output=True, text=True).stdout.strip()
    return {"cpu": cpu, "cores": os.cpu_count(), "commit": commit + ("+" if dirty else ""),
            "python": sys.version.split()[0], "numpy": numpy.__version__,
            "scipy": scipy.__version__, "date": time.strftime("%Y-%m-%d %H:%M %Z")}


def load_average():
    return [round(v, 2) for v in os.getloadavg()]
