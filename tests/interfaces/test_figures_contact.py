"""The contact-spring figures: the κc sweep of the mass critical velocity (result, table, PNG,
deficit first order in 1/κc, incomplete points flagged) and their registration."""

import dataclasses
from fractions import Fraction

import matplotlib
import pytest

matplotlib.use("Agg")

import trackstab_exact as ts  # noqa: E402
from trackstab_exact.errors import IncompleteResultError  # noqa: E402
from trackstab_exact.figures import describe_figure, fig_contact  # noqa: E402

TRACK = (("case3", "1e-2"),)
KAPPAS = (10, 100, 1000)


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("TRACKSTAB_CACHE", str(tmp_path_factory.mktemp("cache")))
        return fig_contact.contact_study(tracks=TRACK, kappa_c=KAPPAS, executor="serial", use_cache=False)


def _gids(fig):
    return {ln.get_gid() for ax in fig.axes for ln in ax.lines}


def test_registered_beside_the_papers_figures():
    figs = ts.available_figures()
    assert {"contact", "contact_lines"} <= set(figs)
    assert "κc" in describe_figure("contact") and "κc" in describe_figure("contact_lines")


def test_the_sweep_is_a_frozen_printable_result(study):
    (s,) = study.sweeps
    assert [p.kappa_c for p in s.points] == [Fraction(k) for k in KAPPAS]
    assert s.rigid.kappa_c is None and s.rigid.found and s.rigid.complete
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.rigid = s.points[0]
    recs = study.to_records()
    assert len(recs) == 1 + len(KAPPAS)
    assert recs[0]["kappa_c"] == "rigid" and all(r["complete"] for r in recs)
    text = str(study)
    assert "rigid" in text and "deficit" in text
    assert "C =" in study.summary()


def test_the_deficit_decreases_with_kappa_c_first_order(study):
    (s,) = study.sweeps
    d = [s.deficit(p) for p in s.points]
    assert all(x > 0 for x in d) and all(s.resolved(p) for p in s.points)
    assert all(a > b for a, b in zip(d, d[1:]))
    assert s.slope() == pytest.approx(-1, abs=0.02)          # first order in 1/κc
    assert s.coefficient() == pytest.approx(float(KAPPAS[0] * d[0]), rel=0.05)


def test_the_png_is_written_through_the_registry(study, tmp_path, monkeypatch):
    monkeypatch.setattr(fig_contact, "contact_study", lambda fast=False, **kw: study)
    written = ts.reproduce_figure("contact", tmp_path, fast=True)
    assert {p.name for p in written} == {"contact_kappa_c.png", "contact_kappa_c.pdf", "contact_kappa_c.csv"}
    assert all(p.stat().st_size > 0 for p in written)
    assert (tmp_path / "contact_kappa_c.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    fig = fig_contact.draw(study)
    assert "slope" in _gids(fig) and not {"incomplete", "missing"} & _gids(fig)
    assert "every point complete" in fig.get_suptitle() and "first order in 1/κc" in fig.get_suptitle()


def test_incomplete_and_missing_points_are_flagged(study):
    (s,) = study.sweeps
    bad = dataclasses.replace(s.points[1], complete=False, note="search incomplete below α_cr")
    gone = fig_contact.ContactPoint(Fraction(10000), None, float("inf"), False, "IncompleteResultError: stalled")
    s2 = dataclasses.replace(s, points=(s.points[0], bad, s.points[2], gone))
    st2 = dataclasses.replace(study, sweeps=(s2,))
    assert [(p.kappa_c, p.found) for _, p in st2.incomplete] == [(Fraction(100), True), (Fraction(10000), False)]
    fig = fig_contact.draw(st2)
    assert {"incomplete", "missing"} <= _gids(fig)
    assert "2 point(s) incomplete or without a result" in fig.get_suptitle()
    rows = {r["kappa_c"]: r for r in st2.to_records()}
    assert rows[Fraction(100)]["complete"] is False and rows[Fraction(100)]["note"]
    assert rows[Fraction(10000)]["alpha_cr"] == "none" and "stalled" in rows[Fraction(10000)]["note"]
    # the slope and C rest on complete points only
    assert s2.slope() == pytest.approx(-1, abs=0.02)


def test_a_failed_search_is_recorded_not_dropped(monkeypatch, tmp_path):
    monkeypatch.setenv("TRACKSTAB_CACHE", str(tmp_path))

    def refuse(params, eta_M, **kw):
        raise IncompleteResultError("a trace stalled below the onset")

    monkeypatch.setattr(fig_contact.ts, "mass_critical_velocity", refuse)  # the figures read the stages via ts.api
    s = fig_contact.kappa_c_sweep("case3", "1e-2", (10,), use_cache=False)
    assert not s.rigid.found and not s.points[0].found
    assert "stalled" in s.points[0].note and s.deficit(s.points[0]) is None
    assert s.to_records()[1]["alpha_cr"] == "none"


# ----------------------------------------------------------------------------- lines with a spring
from trackstab_exact import plotting  # noqa: E402
from trackstab_exact.figures import fig_contact_lines  # noqa: E402


@pytest.fixture(scope="module")
def contact_lines(tmp_path_factory):
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("TRACKSTAB_CACHE", str(tmp_path_factory.mktemp("cache")))
        return fig_contact_lines.contact_lines(True, window=("0.43", "0.46"), executor="serial", use_cache=False)


def test_contact_lines_are_lowered_by_the_spring(contact_lines, tmp_path):
    r = contact_lines
    assert r.kappa_c == (None, Fraction("94.25049"), Fraction(10))
    assert [L.kappa_c for L in r.lines] == list(r.kappa_c)
    lows = [min(float(b.eta_M.min()) for b in L.branches) for L in r.lines]
    assert lows[0] > lows[1] > lows[2]                       # a softer spring lowers the lines
    low10 = max(float(x.max()) for _, x in r.lowering(2))
    low94 = max(float(x.max()) for _, x in r.lowering(1))
    assert 0 < low94 < low10 < 1                              # ηM q²/κc: ~9.4 times larger at κc = 10
    fig = fig_contact_lines.draw(r, inset=None)
    fig.savefig(tmp_path / "contact_lines.png", dpi=60)
    assert (tmp_path / "contact_lines.png").stat().st_size > 0
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert legend[:3] == [f"{w}: {L.n_branches} branch{'es' if L.n_branches != 1 else ''}, none closed"
                          for w, L in zip(("rigid contact", "κc = 94.25049", "κc = 10"), r.lines)]
    assert "1/ηM(κc) = 1/ηM(rigid) + q²/κc" in fig.get_suptitle()


def test_line_plot_takes_one_colour_and_style_per_level(contact_lines):
    levels = list(contact_lines.lines)
    fig = plotting.plot_instability_lines(levels, level_colors=["k", "tab:blue", "tab:red"],
                                          linestyles=["-", "--", ":"], labels=["a", "b", "c"])
    ax = fig.axes[0]
    for L, colour, style in zip(levels, ("k", "tab:blue", "tab:red"), ("-", "--", ":")):
        for b in L.branches:
            (ln,) = [x for x in ax.lines if len(x.get_xdata()) == len(b.alpha) and (x.get_xdata() == b.alpha).all()
                     and matplotlib.colors.same_color(x.get_color(), colour)]
            assert ln.get_linestyle() == style
    handles = ax.get_legend().legend_handles[:3]
    assert [h.get_linestyle() for h in handles] == ["-", "--", ":"]
    with pytest.raises(ValueError, match="one colour per level"):
        plotting.plot_instability_lines(levels, level_colors=["k"])
    with pytest.raises(ValueError, match="one style per level"):
        plotting.plot_instability_lines(levels, linestyles=["-"])
    matplotlib.pyplot.close("all")
