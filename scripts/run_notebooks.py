#!/usr/bin/python3
"""Executes the code cells of notebooks/*.ipynb in order, headless (matplotlib's
Agg backend), as a test that every figure can still be drawn from the tools'
current output. Jupyter is not required; `jupyter nbconvert --execute` works too.

usage: run_notebooks.py BUILD_DIR [NOTEBOOK ...]
"""
import json
import os
import sys
import traceback
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
root = Path(__file__).resolve().parents[1]
build = Path(sys.argv[1]).resolve() if len(sys.argv) > 1 else root / "build"
books = [Path(p) for p in sys.argv[2:]] or sorted((root / "notebooks").glob("*.ipynb"))
os.environ.setdefault("STSP_BIN", str(build / "tools" / "stsp"))
os.environ.setdefault("STSP_FIGURES", str(build / "figures"))

failed = 0
for book in books:
    cells = json.loads(book.read_text())["cells"]
    scope = {"__name__": "__main__"}
    os.chdir(book.parent)
    try:
        for i, cell in enumerate(cells):
            if cell["cell_type"] == "code":
                exec(compile("".join(cell["source"]), f"{book.name}[cell {i}]", "exec"), scope)
        print(f"ok      {book.name}")
    except Exception:
        failed += 1
        print(f"FAILED  {book.name}")
        traceback.print_exc()
    finally:
        import matplotlib.pyplot as plt
        plt.close("all")
print(f"notebooks: {len(books) - failed} passed, {failed} failed")
sys.exit(1 if failed else 0)
