"""What every notebook needs: the `stsp` module, where figures go, how long to
run, and the drawing shared by more than one figure.

    from stsp_notebooks import stsp, plt, run_size, save

* `stsp`: the installed module, else the build tree's (`$STSP_BUILD_DIR`,
  default ../build, `python/` in it).
* Figures are written to `$STSP_FIGURES` (default ../build/figures);
  scripts/render_figures.py sets it to docs/figures.
* `$STSP_NOTEBOOK_QUICK=1` (the test suite) picks small grids and short runs
  so that all notebooks run in about two minutes; otherwise the sizes of the
  figures in docs/figures.
"""
import os
import sys
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap

ROOT = Path(__file__).resolve().parents[1]

try:
    import stsp
except ImportError:
    sys.path.insert(0, str(Path(os.environ.get("STSP_BUILD_DIR", ROOT / "build")) / "python"))
    import stsp

QUICK = os.environ.get("STSP_NOTEBOOK_QUICK", "0") == "1"
FIGURES = Path(os.environ.get("STSP_FIGURES", ROOT / "build" / "figures"))
DPI = 90

# The paper's six regular modes (U_max = 1) and its chaotic sets.
REGULAR = ["T1", "T2", "C1", "S1", "S2", "S3"]
CHAOTIC = ["chaos-U1a", "chaos-U1b", "chaos-U4"]
UNIT_COLORS = ["C0", "C2", "C3"]

matplotlib.rcParams.update({"figure.dpi": DPI, "axes.titlesize": 10, "font.size": 9})


def run_size(quick, full):
    """`quick` under the test suite, `full` otherwise."""
    return quick if QUICK else full


def save(fig, name):
    """Writes the figure as FIGURES/name.png."""
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGURES / f"{name}.png", dpi=DPI)


def presets():
    """The paper's parameter sets by name."""
    return {p["name"]: p for p in stsp.presets()}


def plot_units(ax, series, column, t_min=None, lw=1.0):
    """column{1,2,3} of a series ({t, ...} of arrays) against t, one colour per unit."""
    t = series["t"]
    keep = t >= t_min if t_min is not None else np.ones_like(t, dtype=bool)
    for i, color in enumerate(UNIT_COLORS, start=1):
        ax.plot(t[keep], series[f"{column}{i}"][keep], color, lw=lw, label=f"{column}{i}")


def plot_track(ax, series, title):
    """The robot's centre in the plane of locomotion, with its start marked."""
    ax.plot(series["x"], series["y"], lw=0.6)
    ax.plot(series["x"][0], series["y"][0], "ko", ms=3)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title)


# Phase diagrams: the class of a grid point, its colour and legend. A diagram
# is a grid of class indices over two axes, so any classified (w0, z0) grid
# can be drawn with draw_phase_diagram.
PHASE_CLASSES = ["equilibrium", "cycle: rotating wave", "cycle: other symmetry", "torus", "chaos",
                 "unresolved or failed"]
PHASE_COLORS = ["#dddddd", "#1f77b4", "#9ecae1", "#2ca02c", "#d62728", "#000000"]


def phase_class(kind, symmetry):
    if kind == "cycle":
        return 1 if "rotating" in symmetry else 2
    if kind in PHASE_CLASSES:
        return PHASE_CLASSES.index(kind)
    return len(PHASE_CLASSES) - 1


def phase_grid(scan):
    """(w0 values, z0 values, class grid [z, w]) of an stsp.scan result."""
    w, z = np.unique(scan["w0"]), np.unique(scan["z0"])
    grid = np.full((len(z), len(w)), len(PHASE_CLASSES) - 1)
    for w0, z0, kind, sym in zip(scan["w0"], scan["z0"], scan["kind"], scan["symmetry"]):
        grid[np.searchsorted(z, z0), np.searchsorted(w, w0)] = phase_class(kind, sym)
    return w, z, grid


def draw_phase_diagram(ax, w, z, grid, marks=(), title=""):
    """A class grid over (w0, z0); marks: presets ({name, w0, z0}) drawn as triangles."""
    ax.pcolormesh(w, z, grid, cmap=ListedColormap(PHASE_COLORS), vmin=-0.5,
                  vmax=len(PHASE_CLASSES) - 0.5, shading="nearest")
    for p in marks:
        ax.plot(p["w0"], p["z0"], "k^", ms=6)
        ax.annotate(p["name"], (p["w0"], p["z0"]), xytext=(3, 3), textcoords="offset points",
                    fontsize=8)
    ax.set_xlabel("$w_0$")
    ax.set_ylabel("$z_0$")
    ax.set_title(title)


def phase_legend(fig):
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in PHASE_COLORS]
    fig.legend(handles, PHASE_CLASSES, loc="lower center", ncol=len(PHASE_CLASSES), fontsize=8)


# The robot's phase diagram: the rows of an `stsp robot-scan` file (the
# engine's CSV, its definition on the first line), one marker per embodied
# mode, drawn over an isolated-network diagram.
ROBOT_MARKERS = {"circle": ("o", "#ffffff"), "torus": ("*", "#2ca02c"), "snake": ("s", "#ff7f0e"),
                 "chaos": ("X", "#d62728"), "rest": (".", "#555555"), "other": ("d", "#9467bd")}


def read_robot_scan(path):
    """{column: list of text} of a robot-scan row file."""
    import csv
    with open(path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    head, body = rows[0], rows[1:]
    return {name: [r[i] for r in body] for i, name in enumerate(head)}


def draw_robot_modes(ax, rows, sweep=""):
    """Markers of each point's mode (column mode, or mode_up / mode_down with
    sweep "_up" / "_down"); with both sweeps, points where they disagree ringed."""
    w0 = np.array(rows["w0"], dtype=float)
    z0 = np.array(rows["z0"], dtype=float)
    modes = np.array(rows["mode" + sweep])
    for mode, (marker, color) in ROBOT_MARKERS.items():
        keep = modes == mode
        if keep.any():
            ax.scatter(w0[keep], z0[keep], marker=marker, c=color, s=28, label=mode,
                       edgecolors="k", linewidths=0.3, zorder=3)
    if "hysteresis" in rows:
        hyst = np.array(rows["hysteresis"]) == "yes"
        ax.scatter(w0[hyst], z0[hyst], marker="o", s=90, facecolors="none", edgecolors="r",
                   linewidths=0.8, label="sweeps differ", zorder=4)
