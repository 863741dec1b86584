"""The dense (q, α) tables of the six polynomials of K stacked for single-point evaluation (read
by the single-point path, its compiled kernel and the kernel's rows at one α)."""

from __future__ import annotations

import dataclasses

import numpy as np

from .model import POLY_NAMES


@dataclasses.dataclass(frozen=True)
class PointStack:
    """The dense tables of the six polynomials stacked for single-point evaluation: one
    contraction gives every coefficient at (q, α), one matrix product the columns
    [d3, d3', d3'', d2, d2', ∂q d3, ∂q d3', ∂q d2, ∂α d3, ∂α d3', ∂α d2] (ascending in p)."""

    T: np.ndarray      # (L, NQ, NA) complex
    A3: np.ndarray     # |d3 table| (n+1, NQ, NA)
    D: np.ndarray      # (11 (n+1), L) real selection/derivative map
    n: int
    m: int             # degree of d2
    nqa3: int          # nq + na of the d3 table (its evaluation error bound)
    dl: np.ndarray     # (11 (n+1),) the one coefficient each row of D selects (-1: none) …
    df: np.ndarray     # … and its factor (the compact D of the compiled kernel)


def _stacked(tabs, rows, dtype):
    """The tables one above the other (table i from row Σ rows[:i]), zero-padded to the widest
    in every other dimension."""
    tail = tuple(max(t.shape[d] for t in tabs) for d in range(1, tabs[0].ndim))
    out = np.zeros((sum(rows),) + tail, dtype=dtype)
    o = 0
    for t, k in zip(tabs, rows):
        out[(slice(o, o + t.shape[0]),) + tuple(slice(0, w) for w in t.shape[1:])] = t
        o += k
    return out


def point_stack(model, dtype=complex) -> PointStack:
    """:class:`PointStack` of ``model`` in ``dtype`` (cached on the model)."""
    return model.derived(("_point_stack", np.dtype(dtype).str), lambda: _build_point_stack(model, dtype))


def _build_point_stack(model, dtype) -> PointStack:
    tabs = [model.dense(name, dtype) for name in POLY_NAMES]
    offs = np.cumsum([0] + [t.shape[0] for t in tabs])
    T = _stacked(tabs, [t.shape[0] for t in tabs], dtype)
    NQ, NA = T.shape[1:]
    n = tabs[0].shape[0] - 1
    m = tabs[1].shape[0] - 1
    A3 = np.zeros((n + 1, NQ, NA), dtype=np.abs(tabs[0]).dtype)
    A3[:, :tabs[0].shape[1], :tabs[0].shape[2]] = np.abs(tabs[0])
    D = np.zeros((11, n + 1, offs[-1]))

    def put(col, poly, der):
        o, size = offs[poly], tabs[poly].shape[0]
        for k in range(der, size):
            fac = 1
            for j in range(der):
                fac *= k - j
            D[col, k - der, o + k] = fac

    for col, (poly, der) in enumerate(((0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (2, 0), (2, 1),
                                       (3, 0), (4, 0), (4, 1), (5, 0))):
        put(col, poly, der)
    D = D.reshape(11 * (n + 1), -1)
    dl = np.where(D.any(axis=1), np.argmax(D != 0, axis=1), -1).astype(np.int64)
    df = D[np.arange(D.shape[0]), np.maximum(dl, 0)] * (dl >= 0)
    return PointStack(T, A3, D.astype(np.abs(tabs[0]).dtype), n, m,
                      tabs[0].shape[1] + tabs[0].shape[2], dl, df.astype(float))


def tiny_point_stack() -> PointStack:
    """A stack of one linear d3 = p (all else zero): what compiling the kernels on needs."""
    T = np.zeros((2, 1, 1), np.complex128)
    T[1] = 1.0
    dl = np.full(22, -1, np.int64)
    dl[0], dl[1] = 0, 1
    return PointStack(T, np.ones((2, 1, 1)), np.zeros((22, 2)), 1, 0, 2, dl, np.ones(22))


@dataclasses.dataclass(frozen=True)
class PointStackDD:
    """:class:`PointStack`'s tables as double-double (T ≈ Th + Tl, the exact coefficients to
    2⁻¹⁰⁶), for the double-double tier; the other fields as there."""

    Th: np.ndarray
    Tl: np.ndarray
    A3: np.ndarray
    n: int
    m: int
    nqa3: int
    dl: np.ndarray
    df: np.ndarray


def point_stack_dd(model) -> PointStackDD:
    """:class:`PointStackDD` of ``model`` (cached on the model)."""
    return model.derived("_point_stack_dd", lambda: _build_point_stack_dd(model))


def _build_point_stack_dd(model) -> PointStackDD:
    base = point_stack(model)
    his, los = zip(*(model.dense_dd(name) for name in POLY_NAMES))
    rows = [t.shape[0] for t in his]
    return PointStackDD(_stacked(his, rows, complex), _stacked(los, rows, complex), base.A3, base.n,
                        base.m, base.nqa3, base.dl, base.df)


@dataclasses.dataclass(frozen=True)
class AlphaStack:
    """The six polynomials at one exact α stacked like :class:`PointStack` (same rows, same
    selection map): coefficients as polynomials in q, in p or (``shifted``) in x = p − q/α, from
    the exactly rounded per-α tables of the float mode.  ``nq``: q-terms of d3 (its evaluation
    error bound, 4·nq·ε as in the float mode)."""

    Tq: np.ndarray     # (L, NQ) complex
    A3q: np.ndarray    # (n+1, NQ) |d3 coefficients|
    nq: int


def alpha_stack(model, alpha, shifted: bool = False, nsum: int = 3) -> AlphaStack:
    """:class:`AlphaStack` of ``model`` at the exact α (cached per α, the last 256).  ``nsum``: 1
    (K only), 2 (and ∂K/∂q) or 3 (and ∂K/∂α): the derivative tables not needed are left zero."""
    return model.derived(("_alpha_stack", alpha, shifted, nsum), lambda: _build_alpha_stack(model, alpha, shifted, nsum),
                         family_limit=256)


def _build_alpha_stack(model, alpha, shifted: bool, nsum: int) -> AlphaStack:
    get = model.shifted_polys_float if shifted else model.alpha_polys_float
    needed = {"d3": 1, "d2": 1, "d3_dq": 2, "d2_dq": 2, "d3_dalpha": 3, "d2_dalpha": 3}
    sizes = [model.dense(name).shape[0] for name in POLY_NAMES]
    tabs = [get(name, alpha, complex) if needed[name] <= nsum else np.zeros((k, 1), complex)
            for name, k in zip(POLY_NAMES, sizes)]
    Tq = _stacked(tabs, sizes, complex)
    NQ = Tq.shape[1]
    A3q = np.zeros((sizes[0], NQ))
    A3q[:, :tabs[0].shape[1]] = np.abs(tabs[0])
    return AlphaStack(Tq, A3q, tabs[0].shape[1])
