"""The notebooks execute (at reduced resolution) and stay in sync with their paired scripts.

Each notebook reads ``TRACKSTAB_FAST`` (set to 1 here) to pick a coarse resolution, so a broken
notebook fails CI without the cost of the full figure.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
jupytext = pytest.importorskip("jupytext")
nbclient = pytest.importorskip("nbclient")

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def _sources(nb):
    return [(c.cell_type, c.source.strip()) for c in nb.cells]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_paired_and_stripped(path):
    nb = nbformat.read(path, as_version=4)
    script = path.with_suffix(".py")
    assert script.exists(), f"{path.name} has no paired script (jupytext --sync)"
    assert _sources(jupytext.read(script)) == _sources(nb), f"{path.name} and {script.name} differ: run jupytext --sync"
    for c in nb.cells:
        if c.cell_type == "code":
            assert not c.get("outputs"), f"{path.name}: commit notebooks without outputs"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_executes_fast(path, tmp_path, monkeypatch):
    monkeypatch.setenv("TRACKSTAB_FAST", "1")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("TRACKSTAB_CACHE", str(tmp_path / "cache"))
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors
