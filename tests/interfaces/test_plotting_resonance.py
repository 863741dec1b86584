"""Tests of the dispersion-diagram plot (plotting/resonance.py)."""

from __future__ import annotations

import numpy as np

import trackstab_exact as ts
from trackstab_exact import TrackParams, plotting


def test_plot_dispersion_marks_every_resonance(tmp_path):
    P = TrackParams.preset("case1")
    table = ts.critical_velocities(P, 15)
    fig = plotting.plot_dispersion(P, table)
    ax1, ax2 = fig.axes[:2]
    # panel (b): one marker per resonance at (p, α)
    pts = [ln.get_xydata() for ln in ax2.lines if len(ln.get_xdata()) == 1]
    assert len(pts) == len(table)
    for xy, r in zip(pts, table):
        assert np.allclose(xy[0], [float(r.p), float(r.alpha)])
    # panel (a): tangent line through the origin of slope α and a tangency marker at (p, α p)
    marks = [ln.get_xydata()[0] for ln in ax1.lines if len(ln.get_xdata()) == 1]
    for xy, r in zip(marks, table):
        assert np.allclose(xy, [float(r.p), float(r.alpha) * float(r.p)])
    fig.savefig(tmp_path / "d.png")
    assert (tmp_path / "d.png").stat().st_size > 10_000


def test_plot_dispersion_computes_table_and_linear_axes():
    fig = plotting.plot_dispersion(TrackParams.preset("case4"), log=False, p_max=1.5)
    assert fig.axes[0].get_xscale() == "linear" and fig.axes[0].get_xlim()[1] == 1.5


def test_plot_dispersion_in_physical_units():
    """With a scaling the opposite axes show pχ in rad/m, ϖ in Hz and α in km/h: their limits are
    the panel's limits times the scales of PhysicalScaling."""
    sc = TrackParams.from_physical(EI="6.4e6", m=60, m_s=228, m_b=960, k_p="48e6", k_b="108e6", k_f="60e6")
    fig = plotting.plot_dispersion(sc.params, scaling=sc)
    fig.canvas.draw()
    ax1, ax2 = fig.axes[:2]
    kmh = float(sc.velocity_kmh(1))
    hz = float(sc.frequency_hz(1))
    per_m = float(1 / sc.length_m(1))
    for ax, right, factor in ((ax1, "f [Hz]", hz), (ax2, "v [km/h]", kmh)):
        top = next(c for c in ax.child_axes if c.get_xlabel() == "wavenumber pχ [rad/m]")
        side = next(c for c in ax.child_axes if c.get_ylabel() == right)
        assert np.allclose(top.get_xlim(), np.array(ax.get_xlim()) * per_m, rtol=1e-12)
        assert np.allclose(side.get_ylim(), np.array(ax.get_ylim()) * factor, rtol=1e-12)
    assert not plotting.plot_dispersion(sc.params).axes[0].child_axes
