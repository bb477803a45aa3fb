#!/usr/bin/python3
"""Renders the figures of docs/figures by running every notebook on Jupyter's
executor (nbclient) at full size, with the figures going to docs/figures.
The computations are deterministic and matplotlib's PNGs carry no date, so
re-running it reproduces the committed files.

usage: scripts/render_figures.py [BUILD_DIR]      (default: build)
Takes a few minutes; needs the Python module built in BUILD_DIR/python.
"""
import os
import sys
from pathlib import Path

import nbformat
from nbclient import NotebookClient

root = Path(__file__).resolve().parents[1]
build = Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else root / "build"
figures = root / "docs" / "figures"
os.environ.update({
    "PYTHONPATH": os.pathsep.join([str(build / "python"), os.environ.get("PYTHONPATH", "")]),
    "STSP_FIGURES": str(figures),
    "STSP_NOTEBOOK_QUICK": "0",
    "MPLBACKEND": "Agg",
    "PYDEVD_DISABLE_FILE_VALIDATION": "1",
})
for book in sorted((root / "notebooks").glob("*.ipynb")):
    print(f"running {book.name}", flush=True)
    nb = nbformat.read(book, as_version=4)
    NotebookClient(nb, timeout=1800, kernel_name="python3",
                   resources={"metadata": {"path": str(book.parent)}}).execute()
for png in sorted(figures.glob("*.png")):
    print(f"{png.relative_to(root)}  {png.stat().st_size // 1024} KiB")
