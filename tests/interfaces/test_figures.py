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


# ----------------------------------------------------------------------------- readable line figures
import dataclasses  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")

from trackstab_exact import plotting  # noqa: E402
from trackstab_exact.figures import describe_figure, fig_13_19  # noqa: E402

CASE4_6 = ts.TrackParams.preset("case4").with_damping("1e-6")
WINDOW = ("0.445", "0.455")


@pytest.fixture(scope="module")
def lines():
    return ts.instability_lines(CASE4_6, WINDOW, 1e4, executor="serial", progress=False)


@pytest.fixture(scope="module")
def resonances():
    return ts.critical_velocities(ts.TrackParams.preset("case4"), digits=15)


def _branch_curves(ax, lines):
    """The Line2D of each branch (drawn from the branch's own α samples)."""
    out = []
    for b in lines.branches:
        out += [ln for ln in ax.lines if len(ln.get_xdata()) == len(b.alpha)
                and (ln.get_xdata() == b.alpha).all()]
    return out


def test_one_colour_per_branch_legend_in_words(lines, resonances):
    assert lines.n_branches >= 2
    fig = plotting.plot_instability_lines(lines, resonances)
    ax = fig.axes[0]
    curves = _branch_curves(ax, lines)
    assert len(curves) == lines.n_branches
    colours = {matplotlib.colors.to_hex(c.get_color()) for c in curves}
    assert len(colours) == lines.n_branches
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[:lines.n_branches] == [plotting.branch_description(b, i) for i, b in enumerate(lines)]
    assert all(t.startswith(f"branch {i + 1}: ") for i, t in enumerate(texts[:lines.n_branches]))
    assert "fig_" not in " ".join(texts)


def test_closed_branch_is_marked(lines, resonances):
    b0 = lines.branches[1]
    closed = dataclasses.replace(b0, closed=True, ends=("closed", "closed"))
    L = dataclasses.replace(lines, branches=(lines.branches[0], closed))
    fig = plotting.plot_instability_lines(L, resonances)
    ax = fig.axes[0]
    open_curve, closed_curve = _branch_curves(ax, L)
    assert closed_curve.get_linewidth() > open_curve.get_linewidth()
    j = b0.eta_M.argmin()
    markers = [ln for ln in ax.lines if ln.get_marker() == "o" and len(ln.get_xdata()) == 1]
    assert any(ln.get_xdata()[0] == b0.alpha[j] and ln.get_ydata()[0] == b0.eta_M[j] for ln in markers)
    assert "closed loop" in ax.get_legend().get_texts()[1].get_text()


def test_several_levels_one_colour_per_branch(lines, resonances):
    other = dataclasses.replace(lines, params=CASE4_6.with_damping("1e-4"))
    fig = plotting.plot_instability_lines([lines, other], resonances)
    ax = fig.axes[0]
    curves = _branch_curves(ax, lines)  # the same samples appear twice: once per level
    assert len(curves) == 2 * lines.n_branches
    assert len({matplotlib.colors.to_hex(c.get_color()) for c in curves}) == len(curves)
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[0].startswith("ηp = ηb = ηf = 1e-06: ") and "branch" in texts[0]


def test_resonance_labels_do_not_overlap(lines, resonances):
    """Case 4's CV2, FCV and CV3 lie within 0.02 in α: in the full Fig. 19 window their names
    must still be readable side by side."""
    fig = plotting.plot_instability_lines(lines, resonances, alpha_range=("0.25", "0.8"))
    fig.canvas.draw()
    ax = fig.axes[0]
    labels = [t for t in ax.texts if t.get_gid() == "resonance-label"]
    assert sorted(t.get_text() for t in labels) == ["CV2", "CV3", "FCV"]
    renderer = fig.canvas.get_renderer()
    boxes = [matplotlib.text.Text.get_window_extent(t, renderer) for t in labels]  # the text, not its leader
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            assert not boxes[i].overlaps(boxes[j]), (labels[i].get_text(), labels[j].get_text())


def test_inset_zoom_and_level_with_unstable_intervals(lines, resonances):
    iv = ts.unstable_intervals(CASE4_6, 60, WINDOW, progress=False, executor="serial")
    fig = plotting.plot_instability_lines(lines, resonances, inset=("0.4468", "0.4474"), intervals=iv)
    ax = fig.axes[0]
    insets = [a for a in ax.child_axes if a.get_gid() == "zoom-inset"]
    assert len(insets) == 1
    assert insets[0].get_xlim() == pytest.approx((0.4468, 0.4474))
    assert len(_branch_curves(insets[0], lines)) == lines.n_branches
    # the level ηM = 60 and one shaded span per unstable interval (main axes and inset)
    for a in (ax, insets[0]):
        assert any(list(ln.get_ydata()) == [60, 60] and ln.get_linestyle() == "--" for ln in a.lines)
        spans = [p for p in a.patches if p.get_alpha() == pytest.approx(0.12)]
        assert len(spans) == len(iv) == 2
    legend = " ".join(t.get_text() for t in ax.get_legend().get_texts())
    assert "ηM = 60: unstable for α in [0.447082, 0.447102]" in legend


def test_figure_specs_fast_mode_never_compares_counts_with_the_paper():
    for n in fig_13_19.PROVIDES:
        full, fast = fig_13_19.figure_spec(n), fig_13_19.figure_spec(n, fast=True)
        assert fast.fast and "1e-10" not in fast.levels
        assert float(fast.window[1]) - float(fast.window[0]) <= float(full.window[1]) - float(full.window[0])
        assert all(fast.paper_counts(eta) is None for eta in full.levels)
    assert fig_13_19.figure_spec(19).paper_counts("1e-6") == (6, 1)
    assert fig_13_19.figure_spec(18).paper_counts("1e-10") == (7, 1)


def test_line_figure_titles_in_words(lines, resonances):
    spec = dataclasses.replace(fig_13_19.figure_spec(19, fast=True), levels=("1e-6",), window=WINDOW)
    fig = fig_13_19.draw(spec, [lines], resonances)
    sup = " ".join(fig.get_suptitle().split())
    assert sup.startswith("Fig. 19: instability lines of the moving mass, Case 4") and "fig_19" not in sup
    assert "not comparable with the paper" in sup
    (ax,) = [a for a in fig.axes if a.get_title()]
    title = ax.get_title()
    assert title.startswith("ηp = ηb = ηf = 1e-06\n") and "branches" in title and "the paper" not in title
    assert [a for a in ax.child_axes if a.get_gid() == "zoom-inset"] == []   # fast 19: no inset
    full = dataclasses.replace(spec, fast=False)
    fig = fig_13_19.draw(full, [lines], resonances)
    (ax,) = [a for a in fig.axes if a.get_title()]
    assert "; the paper: 6, 1 closed" in ax.get_title()


def test_each_figure_has_its_own_description(capsys):
    figs = ts.available_figures()
    lines_ = {k: describe_figure(k) for k in figs}
    assert len(set(lines_.values())) == len(figs)
    for k in (6, 13, 17, 18, 19, 9, 12):
        assert lines_[k].startswith(f"Fig. {k}:")
    assert "Case 4" in lines_[19] and "Case 1" in lines_[13] and "Case 4" in lines_[12]
    assert main(["reproduce", "--list"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert any(line.split(None, 1)[0] == "19" and line.split(None, 1)[1] == lines_[19] for line in out)


def test_figure_settings_are_named_fields():
    """The figures table names every setting (no 8-field positional rows): a positional row is refused."""
    spec = fig_13_19.FIGURES["fig_19"]
    with pytest.raises(TypeError):
        fig_13_19.LinesFigure(spec.name, spec.title, spec.case, spec.params, spec.levels, spec.window, spec.top,
                              spec.step)
    assert fig_13_19.LinesFigure(**dataclasses.asdict(spec) | {"params": spec.params}) == spec
    assert all(name == f.name for name, f in fig_13_19.FIGURES.items())


def test_low_damping_tables_are_records_of_the_paper_values():
    from trackstab_exact import paper_values as pv
    from trackstab_exact.figures import low_damping as ld

    assert set(ld.CHECKS) == {17, 18, 19} and all(dataclasses.is_dataclass(c) for c in ld.CHECKS.values())
    assert ld.CHECKS[19].dampings == ("1e-6",) and ld.CHECKS[17].fast_eta_M == (6000,)
    lim = ld.PAPER_LIMITS[19]
    assert (lim.eta_M, lim.stable, lim.unstable, lim.alpha) == (pv.CASE4_LIMIT["eta_M"], pv.CASE4_LIMIT["stable"],
                                                               pv.CASE4_LIMIT["unstable"], pv.CASE4_LIMIT["alpha"])
    assert ld.PAPER_LIMITS[18].alpha is None and ld.PAPER_LIMITS[18].stable == pv.CASE3_STABILITY["stable"]


@pytest.mark.parametrize("draw", [plotting.plot_instability_lines, plotting.plot_qm])
def test_line_plots_refuse_an_unknown_legend_place(draw, lines):
    with pytest.raises(ValueError, match="legend must be"):
        draw(lines, legend="above")
    for place in ("below", "inside", False):
        fig = draw(lines, legend=place)
        assert (fig.axes[0].get_legend() is None) == (place is False)
        matplotlib.pyplot.close(fig)
