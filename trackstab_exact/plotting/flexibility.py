"""Plots of the equivalent flexibility K(0, q) (Eq. 37)."""

from __future__ import annotations

import numpy as np


def plot_flexibility(q, K, *, title: str | None = None, ax=None):
    """Re K and Im K against real q (two panels), marking the zeros of Im K.

    Parameters
    ----------
    q : array of float
    K : array of complex
        Values of K(0, q), e.g. from :func:`trackstab_exact.equivalent_flexibility`.
    """
    import matplotlib.pyplot as plt

    q = np.asarray(q, dtype=float)
    K = np.asarray(K, dtype=complex)
    if ax is None:
        fig, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 5.5), constrained_layout=True)
    else:
        fig = ax[0].figure
    ax[0].plot(q, K.real, lw=1.2)
    ax[0].set_ylabel("Re K(0, q)")
    ax[1].plot(q, K.imag, lw=1.2, color="C1")
    ax[1].axhline(0, color="0.6", lw=0.8)
    s = np.sign(K.imag)
    idx = np.nonzero(s[:-1] * s[1:] < 0)[0]
    if idx.size:
        ax[1].plot(q[idx], np.zeros(idx.size), "k|", ms=10, label="Im K = 0 (grid)")
        ax[1].legend(loc="best", fontsize=8)
    ax[1].set_ylabel("Im K(0, q)")
    ax[1].set_xlabel("q")
    for a in ax:
        a.grid(alpha=0.3)
    if title:
        ax[0].set_title(title)
    return fig
