"""Every notebook runs top to bottom on Jupyter's own executor (nbclient, the
python3 kernel), failing on the first cell that raises; they are numbered 01,
02, ... in order.

Run by CTest (test `notebooks`) with STSP_NOTEBOOK_QUICK=1 (small grids,
short runs), the module on PYTHONPATH and the figures going to the build tree.
"""
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"
BOOKS = sorted(NOTEBOOKS.glob("*.ipynb"))


def test_notebooks_are_numbered_in_order():
    assert BOOKS, f"no notebooks in {NOTEBOOKS}"
    assert [p.name[:3] for p in BOOKS] == [f"{i:02d}_" for i in range(1, len(BOOKS) + 1)]


@pytest.mark.parametrize("path", BOOKS, ids=lambda p: p.stem)
def test_notebook_runs_without_error(path):
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(NOTEBOOKS)}}).execute()
