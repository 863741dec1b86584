"""The figure registry: `reproduce_figure` / `trackstab reproduce` write PNG, PDF and CSV."""

import pytest

import trackstab_exact as ts
from trackstab_exact.cli import main


def test_registry_lists_the_papers_figures():
    figs = ts.available_figures()
    for k in (5, 9, 12, 13, 17, 18, 19, 20, 21, 22, "dispersion", "finite_beam"):
        assert k in figs


def test_reproduce_writes_png_pdf_csv(tmp_path, monkeypatch):
    monkeypatch.setenv("TRACKSTAB_CACHE", str(tmp_path / "cache"))
    written = ts.reproduce_figure("20", tmp_path, fast=True)
    suffixes = {p.suffix for p in written}
    assert {".png", ".pdf", ".csv"} <= suffixes
    assert all(p.exists() and p.stat().st_size > 0 for p in written)


def test_unknown_figure_is_a_clear_error(tmp_path):
    with pytest.raises(ValueError, match="available"):
        ts.reproduce_figure(99, tmp_path)
    assert main(["reproduce", "99", "--out", str(tmp_path)]) == 2


def test_cli_list(capsys):
    assert main(["reproduce", "--list"]) == 0
    assert "20" in capsys.readouterr().out
