"""The Python module against the command line: the same computation gives the
same numbers under the same column names, and the same errors.

Run by CTest (test `python`) with PYTHONPATH pointing at the built module and
STSP_BIN at the built `stsp` binary.
"""
import csv
import io
import math
import os
import re
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import stsp

STSP_BIN = os.environ.get("STSP_BIN", str(Path(__file__).resolve().parents[2] / "build" / "tools" / "stsp"))
DATA = Path(__file__).resolve().parents[2] / "data"


def cli(*args, check=True):
    """Runs the binary; returns (status, stdout, stderr)."""
    p = subprocess.run([STSP_BIN, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"stsp {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p.returncode, p.stdout, p.stderr


def cli_rows(*args):
    """The CSV rows of a command (full precision), as dicts of strings."""
    _, out, _ = cli(*args, "--format", "csv", "--precision", "17")
    return list(csv.DictReader(line for line in out.splitlines() if not line.startswith("#")))


def same_value(text, value):
    """A CLI cell against the module's value: equal numbers, equal text, both empty."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return text == ""
    if isinstance(value, str):
        return text == value
    return float(text) == pytest.approx(float(value), rel=1e-12, abs=1e-300)


def assert_row_equals(row, d):
    assert list(row) == [k for k in d if k in row], "column order"
    for k, text in row.items():
        assert same_value(text, d[k]), f"{k}: CLI {text!r}, module {d[k]!r}"


COLUMN_PATTERNS = None


def known_column(name):
    """Whether `name` is in the vocabulary, directly or through a template."""
    global COLUMN_PATTERNS
    if COLUMN_PATTERNS is None:
        COLUMN_PATTERNS = []
        for c in stsp.columns():
            p = re.escape(c["column"])
            p = p.replace(r"\{k\}", r"\d+")
            for t in ("state", "observable", "parameter"):
                p = p.replace(r"\{" + t + r"\}", r"[A-Za-z_][A-Za-z0-9_]*")
            COLUMN_PATTERNS.append(re.compile(p + r"\Z"))
    return any(p.match(name) for p in COLUMN_PATTERNS)


# --- The model and its presets ------------------------------------------------

def test_presets_are_the_rows_of_the_data_file():
    with open(DATA / "presets.csv") as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    got = stsp.presets()
    assert [p["name"] for p in got] == [r["name"] for r in rows]
    assert [p["z0"] for p in got] == [float(r["z0"]) for r in rows]


def test_parameters_of_a_preset_are_those_of_the_cli_metadata():
    _, out, _ = cli("simulate", "--preset", "chaos-U4", "--t-end", "0.1", "--format", "json")
    import json
    meta = json.loads(out)["metadata"]["parameters"]["chaos-U4"]
    assert stsp.parameters(preset="chaos-U4") == pytest.approx(meta)
    assert stsp.parameters(preset="C1", set={"z0": 650})["z0"] == 650


def test_model_info_names_the_state_of_the_network():
    info = stsp.model_info(preset="C1")
    assert info["dim"] == 9 and info["state_names"][:3] == ["x1", "x2", "x3"]
    assert stsp.model_info(model="lorenz")["parameters"] == pytest.approx(
        {"sigma": 10, "rho": 28, "beta": 8 / 3})


def test_data_directory_of_the_build_tree_is_the_source_data():
    assert Path(stsp.data_directory()).resolve() == DATA.resolve()


def test_version_is_the_binary_version():
    _, out, _ = cli("--version")
    assert out.splitlines()[0] == f"stsp {stsp.__version__}"
    assert stsp.library_versions() in out


# --- Same numbers, same names as the CLI ----------------------------------------

def test_orbit_period_printed_by_python_equals_the_cli_period():
    py = subprocess.run([sys.executable, "-c", 'import stsp; print(stsp.orbit(preset="C1")["period_s"])'],
                        capture_output=True, text=True, check=True, env=os.environ).stdout
    row = cli_rows("orbit", "--preset", "C1")[0]
    assert float(py) == float(row["period_s"])


def test_orbit_record_equals_the_cli_row_with_multipliers():
    d = stsp.orbit(preset="S2")
    row = cli_rows("orbit", "--preset", "S2", "--multipliers")[0]
    assert_row_equals(row, d)
    extras = set(d) - set(row)
    assert extras == {"multipliers", "eigenvalues", "orbit"}
    mu = d["multipliers"]
    assert mu.dtype == np.complex128 and len(mu) == 9
    assert np.abs(mu) == pytest.approx([d[f"mu{k}_abs"] for k in range(1, 10)], rel=1e-12)
    assert abs(mu[np.argmin(np.abs(mu - 1))] - 1) == pytest.approx(d["mu_trivial_err"], rel=1e-9)


def test_orbit_samples_equal_the_cli_orbit_file(tmp_path):
    d = stsp.orbit(preset="C1", samples=120)
    f = tmp_path / "orbit.csv"
    cli("orbit", "--preset", "C1", "--samples", "120", "--orbit-file", str(f))
    rows = list(csv.DictReader(line for line in f.read_text().splitlines() if not line.startswith("#")))
    o = d["orbit"]
    assert list(o) == list(rows[0])
    assert len(o["t"]) == len(rows) == 121
    for k in ("t", "x1", "phi3"):
        assert o[k] == pytest.approx([float(r[k]) for r in rows], rel=1e-11, abs=1e-12)


def test_orbit_census_from_random_starts_equals_the_cli():
    got = stsp.orbit(preset="C1", starts=3, seed=3)
    rows = cli_rows("orbit", "--preset", "C1", "--starts", "3", "--seed", "3", "--multipliers")
    assert len(got) == len(rows)
    for row, d in zip(rows, got):
        assert_row_equals(row, d)


def test_simulate_series_equals_the_cli_series():
    d = stsp.simulate(preset="C1", t_end=2, dt=0.05)
    rows = cli_rows("simulate", "--preset", "C1", "--t-end", "2", "--dt", "0.05")
    assert list(d) == list(rows[0])
    assert all(isinstance(v, np.ndarray) and v.dtype == np.float64 for v in d.values())
    for k in d:
        assert d[k] == pytest.approx([float(r[k]) for r in rows], rel=1e-12, abs=1e-300)


def test_equilibria_records_equal_the_cli_rows():
    got = stsp.equilibria(preset="C1", seeds=40)
    rows = cli_rows("equilibria", "--preset", "C1", "--seeds", "40")
    assert len(got) == len(rows) > 0
    for row, d in zip(rows, got):
        assert_row_equals(row, d)


def test_lyapunov_record_equals_the_cli_row():
    d = stsp.lyapunov(preset="C1", duration=100, transient=20, running=True)
    row = cli_rows("lyapunov", "--preset", "C1", "--duration", "100", "--transient", "20")[0]
    assert_row_equals(row, d)
    assert d["exponents"] == pytest.approx([d[f"lambda{k}"] for k in range(1, 10)], rel=1e-15)
    assert len(d["running"]["t"]) >= 100 and "lambda9" in d["running"]


def test_lyapunov_spectrum_of_c1_agrees_with_its_floquet_exponents():
    spectrum = stsp.lyapunov(preset="C1", duration=1000)
    cycle = stsp.orbit(preset="C1")
    lam = np.sort(spectrum["exponents"])[::-1]
    flo = np.array([cycle[f"floquet{k}"] for k in range(1, 10)])
    assert np.abs(lam - flo).max() < 0.05


def test_continuation_branch_equals_the_cli_branch():
    d = stsp.continuation(preset="C1", branch="equilibrium", param="z0", to=0)
    args = ("continue", "--preset", "C1", "--branch", "equilibrium", "--param", "z0", "--to", "0")
    rows = cli_rows(*args)
    assert cli(*args)[2].endswith(d["summary"])
    points = d["points"]
    assert list(points) == list(rows[0]) and len(points["index"]) == len(rows)
    for k in ("z0", "x1"):
        assert points[k] == pytest.approx([float(r[k]) for r in rows], rel=1e-12, abs=1e-300)
    assert list(points["type"]) == [r["type"] for r in rows]
    special = [r for r in rows if r["type"]]
    assert len(d["special"]) == len(special)
    for row, s in zip(special, d["special"]):
        assert_row_equals(row, s)



def assert_curve_equals_the_cli(d, args, keys):
    """The curve d from Python has the rows, columns and summary of `stsp` with args."""
    rows = cli_rows(*args)
    assert cli(*args)[2].endswith(d["summary"])
    points = d["points"]
    assert list(points) == list(rows[0]) and len(points["index"]) == len(rows)
    for k in keys:
        assert points[k] == pytest.approx([float(r[k]) for r in rows], rel=1e-12, abs=1e-300)
    assert list(points["type"]) == [r["type"] for r in rows]
    return points


def test_curve_equals_the_cli_curve():
    d = stsp.curve(preset="C1", type="H", start="z0", vary="w0", to=250)
    args = ("curve", "--preset", "C1", "--type", "H", "--start", "z0", "--vary", "w0", "--to", "250")
    points = assert_curve_equals_the_cli(d, args, ("z0", "w0", "x1"))
    assert "GH" in list(points["type"])

def test_cycle_curve_equals_the_cli_curve():
    # A PD point of the rotating wave's z0 branch from C1, followed in w0 as `stsp curve --type PD`.
    kw = dict(preset="C1", type="PD", start="z0", start_to=150, vary="w0", to=192, at=[191])
    d = stsp.curve(**kw)
    args = ("curve", "--preset", "C1", "--type", "PD", "--start", "z0", "--start-to", "150",
            "--vary", "w0", "--to", "192", "--at", "191")
    points = assert_curve_equals_the_cli(d, args, ("z0", "w0", "period_s", "x1"))
    assert d["completed"] and not d["failed"]
    uz = [s for s in d["special"] if s["type"] == "UZ"]
    assert len(uz) == 1 and uz[0]["w0"] == pytest.approx(191, abs=1e-9)
    # Every point's own check: the multiplier at -1 within the tolerance printed beside it.
    assert np.all(points["distance"] <= points["tolerance"])


def test_cycle_curve_that_stops_raises_unless_partial():
    # The fold of cycles met going down from C1 stops short of w0 = 150 (its step size collapses).
    kw = dict(preset="C1", type="LPC", start="z0", start_to=150, vary="w0", to=150)
    with pytest.raises(stsp.NumericalError, match="curve incomplete"):
        stsp.curve(**kw)
    d = stsp.curve(**kw, partial=True)
    assert d["failed"] and not d["completed"]
    w0 = d["points"]["w0"]
    assert "step size" in d["status"] and d["summary"].startswith("LPC curve of cycles")
    assert len(w0) > 5 and w0[0] == pytest.approx(190) and 150 < w0[-1] < 180
    assert np.all(d["points"]["distance"] <= d["points"]["tolerance"])
    with pytest.raises(stsp.InputError, match="switch"):
        stsp.curve(preset="C1", type="H", start="z0", vary="w0", to=150, switch=1)


def test_ns_curve_of_the_doubled_cycle_equals_the_cli_curve():
    # The NS point of the branch switched at the first PD below C1, followed in w0.
    kw = dict(preset="C1", type="NS", start="z0", start_to=150, switch=1, vary="w0", to=190.5)
    d = stsp.curve(**kw)
    args = ("curve", "--preset", "C1", "--type", "NS", "--start", "z0", "--start-to", "150",
            "--switch", "1", "--vary", "w0", "--to", "190.5")
    points = assert_curve_equals_the_cli(d, args, ("z0", "w0", "period_s", "ns_kappa", "x1"))
    assert d["completed"] and not d["failed"]
    # Before the 1:2 resonance at w0 = 190.94 every point is an NS point, on the unit circle
    # within the tolerance printed beside it.
    assert set(points["ns_kind"]) == {"ns"}
    assert np.all(np.abs(points["ns_kappa"]) < 1)
    assert np.all(points["distance"] <= points["tolerance"])


def test_scan_rows_equal_the_cli_row_file(tmp_path):
    grid = dict(w0="180:200:2", z0="560:600:3", lyapunov_duration=0, threads=2)
    d = stsp.scan(**grid)
    f = tmp_path / "scan.csv"
    cli("scan", "--w0", grid["w0"], "--z0", grid["z0"], "--lyapunov-duration", "0", "--threads", "2",
        "--precision", "17", "-o", str(f))
    rows = list(csv.DictReader(line for line in f.read_text().splitlines() if not line.startswith("#")))
    assert list(d) == list(rows[0]) and len(d["index"]) == len(rows) == 6
    for i, row in enumerate(rows):
        assert_row_equals(row, {k: (v[i].item() if isinstance(v[i], np.generic) else v[i]) for k, v in d.items()})


def test_robot_summary_and_series_equal_the_cli(tmp_path):
    d = stsp.robot(preset="C1", t_end=10, sample=0.05)
    series = tmp_path / "series.csv"
    rows = cli_rows("robot", "--preset", "C1", "--t-end", "10", "--sample", "0.05", "--series", str(series))
    assert len(d["summary"]) == len(rows) == 1
    assert_row_equals(rows[0], d["summary"][0])
    msd = d["summary"][0]["msd"]
    assert len(msd["tau_s"]) == len(msd["d2_m2"]) >= 2
    slope = np.polyfit(np.log(msd["tau_s"]), np.log(msd["d2_m2"]), 1)[0]
    assert slope == pytest.approx(d["summary"][0]["msd_exponent"], rel=1e-9)
    srows = list(csv.DictReader(series.read_text().splitlines()))
    s = d["series"]
    assert list(s) == list(srows[0]) and len(s["t"]) == len(srows) == 201
    for k in ("t", "x", "qz", "xa1", "xt3", "phi2"):
        assert s[k] == pytest.approx([float(r[k]) for r in srows], rel=1e-8, abs=1e-10)
    assert s["robot"].dtype == np.int64


def test_analyse_record_equals_the_cli_row():
    d = stsp.analyse(preset="S1", lyapunov_duration=0)
    row = cli_rows("analyse", "--preset", "S1", "--lyapunov-duration", "0")[0]
    assert_row_equals(row, d)


def test_every_key_of_every_result_is_a_vocabulary_column():
    extras = {"multipliers", "eigenvalues", "orbit", "exponents", "standard_errors", "verdict_rule",
              "running", "points", "special", "status", "completed", "summary", "series", "msd"}
    results = [stsp.orbit(preset="C1", samples=12), stsp.lyapunov(preset="C1", duration=20, transient=5),
               stsp.robot(preset="S2", t_end=5)["summary"][0], stsp.equilibria(preset="T1", seeds=5)[0],
               stsp.simulate(model="van-der-pol", t_end=1), stsp.scan(w0="190", z0="600", lyapunov_duration=0)]
    for r in results:
        for k in r:
            assert k in extras or known_column(k), k


# --- Errors ---------------------------------------------------------------------

def cli_message(*args):
    status, _, err = cli(*args, check=False)
    line = err.strip().splitlines()[-1]
    return status, re.sub(r"^stsp: (error|numerical failure): ", "", line)


def test_bad_input_raises_an_input_error_with_the_cli_message():
    status, message = cli_message("orbit", "--preset", "C9")
    assert status == 2
    with pytest.raises(stsp.InputError) as e:
        stsp.orbit(preset="C9")
    assert isinstance(e.value, ValueError) and isinstance(e.value, stsp.Error)
    assert str(e.value) == message


def test_a_bad_parameter_value_raises_the_cli_message():
    status, message = cli_message("simulate", "--preset", "C1", "--set", "tu=-1")
    assert status == 2
    with pytest.raises(ValueError, match=re.escape(message)):
        stsp.simulate(preset="C1", set={"tu": -1})
    with pytest.raises(stsp.InputError, match="integrator 'euler'"):
        stsp.simulate(preset="C1", method="euler")


def test_a_numerical_failure_raises_a_numerical_error_with_the_cli_message():
    status, message = cli_message("orbit", "--preset", "C1", "--t-max", "11")
    assert status == 3
    with pytest.raises(stsp.NumericalError) as e:
        stsp.orbit(preset="C1", t_max=11)
    assert isinstance(e.value, RuntimeError)
    assert str(e.value) == message


# --- Ctrl-C ----------------------------------------------------------------------

@pytest.mark.parametrize("call", [
    # Lyapunov's progress comes at every percent of the averaging time.
    "stsp.lyapunov(preset='C1', duration=1e5)",
    "stsp.robot(preset='C1', t_end=1e5, series=False)",
    "stsp.scan(w0='150:300:40', z0='0:800:40', threads=2)",
])
def test_ctrl_c_interrupts_a_long_call(call):
    script = textwrap.dedent(f"""
        import sys, stsp
        print("started", flush=True)
        try:
            {call}
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(0)
        print("finished", flush=True)
    """)
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=os.environ)
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.0)  # into the computation
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=120)  # a bound on a hang, not a measurement
    except subprocess.TimeoutExpired:
        p.kill()
        raise AssertionError(f"{call} did not stop on SIGINT")
    assert out.strip() == "interrupted", err
    assert p.returncode == 0
