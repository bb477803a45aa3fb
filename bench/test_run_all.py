#!/usr/bin/python3
"""The plumbing of bench/run_all.sh on its quick jobs: every section gives
rows with finite positive times, the baselines beside them, the checks of
the run; the table printed is the one a rewrite of docs/benchmarks.md (here
a copy of it) puts between its markers, and the figure is written. Times are
not judged: the quick jobs are not the documented ones.

usage: bench/test_run_all.py BUILD_DIR
"""
import json
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
SECTIONS = ["integrate", "orbit", "lyapunov", "scan", "continuation", "robot", "robot-scan",
            "network"]
WITH_BASELINE = {"integrate", "orbit", "lyapunov", "scan", "robot", "robot-scan"}


def fail(msg):
    sys.exit(f"test_run_all: {msg}")


def main():
    build = Path(sys.argv[1]).resolve()
    with tempfile.TemporaryDirectory(prefix="stsp-bench-test-") as tmp:
        tmp = Path(tmp)
        js = tmp / "results.json"
        # Through the shell entry point, which picks /usr/bin/python3 itself
        # whatever python3 the PATH finds first.
        run = subprocess.run([str(HERE / "run_all.sh"), str(build), "--quick", "--json", str(js)],
                             capture_output=True, text=True)
        if run.returncode != 0:
            fail(f"run_all.sh --quick failed ({run.returncode}):\n{run.stderr[-3000:]}")
        table = run.stdout.strip()
        res = json.loads(js.read_text())
        if not res.get("quick"):
            fail("the JSON does not say it is a quick run")
        for key in ("load_before", "load_after"):
            if len(res.get(key, [])) != 3:
                fail(f"{key} is not a 1, 5, 15 min load average: {res.get(key)}")
        if "load average" not in table or "Quick mode" not in table:
            fail("the table does not give the load average or the quick-mode warning")
        for name in SECTIONS:
            sec = res["sections"].get(name)
            if not sec or not sec.get("rows"):
                fail(f"section {name} has no rows")
            for r in sec["rows"]:
                if not (isinstance(r["cpu_s"], float) and math.isfinite(r["cpu_s"])
                        and r["cpu_s"] > 0):
                    fail(f"{name}: row {r['work']} / {r['toolkit']} has CPU time {r['cpu_s']}")
                if name != "network" and r["work"] not in table:
                    fail(f"{name}: row {r['work']} is not in the printed table")
            if name in WITH_BASELINE and not any(r["baseline_cpu_s"] for r in sec["rows"]):
                fail(f"section {name} has no baseline measured beside it")
            if not sec.get("checks"):
                fail(f"section {name} reports no checks")
        if "DIFFERENT" in table:
            fail("a check reports different results")
        # The docs are regenerated from the JSON: the copy's marked section
        # must be the printed table, and the rest of the page unchanged.
        doc = tmp / "benchmarks.md"
        shutil.copy(HERE.parent / "docs" / "benchmarks.md", doc)
        readme = tmp / "README.md"
        shutil.copy(HERE.parent / "README.md", readme)
        fig = tmp / "network_scaling.png"
        subprocess.run([str(HERE / "bench_report.py"), str(js), "--doc", str(doc), "--readme",
                        str(readme), "--figure", str(fig)], check=True)
        text = doc.read_text()
        begin, end = "<!-- bench/run_all.sh: begin -->", "<!-- bench/run_all.sh: end -->"
        inner = text.split(begin, 1)[1].split(end, 1)[0].strip()
        if inner != table:
            fail("the regenerated docs section differs from the printed table")
        orig = (HERE.parent / "docs" / "benchmarks.md").read_text()
        if text.split(begin)[0] != orig.split(begin)[0] or text.split(end)[1] != orig.split(end)[1]:
            fail("the rewrite changed the page outside its markers")
        # The README's targets: every section's target judged, and the same
        # table as the one inside the printed report.
        tb, te = "<!-- bench/run_all.sh targets: begin -->", "<!-- bench/run_all.sh targets: end -->"
        goals = readme.read_text().split(tb, 1)[1].split(te, 1)[0].strip()
        # The quick jobs are not the targets' jobs (no 16 x 16 robot scan, no
        # Lorenz spectrum): those rows must say so, not judge another job.
        verdicts = [l.rsplit("|", 2)[-2].strip() for l in goals.splitlines()
                    if l.startswith("| 1")]
        if len(verdicts) < 13 or not set(verdicts) <= {"met", "missed", "not measured"}:
            fail(f"the README's targets table does not list every target:\n{goals}")
        if not any(l.startswith("| 12 | 16 × 16") and l.endswith("| not measured |")
                   for l in goals.splitlines()):
            fail("the quick run's 2 x 4 robot scan was judged against the 16 x 16 target")
        if goals not in table:
            fail("the README's targets table is not the one in the printed report")
        rorig = (HERE.parent / "README.md").read_text()
        if (readme.read_text().split(tb)[0] != rorig.split(tb)[0]
                or readme.read_text().split(te)[1] != rorig.split(te)[1]):
            fail("the rewrite changed the README outside its markers")
        if not fig.exists() or fig.stat().st_size < 1000:
            fail("the network figure was not written")
    print("test_run_all: quick run, JSON, table and docs rewrite consistent")


if __name__ == "__main__":
    main()
