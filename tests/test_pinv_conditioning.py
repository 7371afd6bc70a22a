"""The float64 quaternion pseudoinverse on ill-conditioned inputs (issue #15, the pinv defect).

``QMatrix.from_complex_adjoint`` used to read ``A^+`` from the top block row of ``chi(A)^+`` only;
the Penrose condition ``(AX)^H = AX`` then degraded like ``cond^2 eps``.  The reference here is
the *exact* pseudoinverse of the float64 input (exact tier, real representation), rounded to
float64: the Penrose residuals of the float64 answer, evaluated exactly, must be within a small
multiple of what that rounded exact answer achieves: ``AXA = A``, ``(AX)^H = AX`` and
``(XA)^H = XA`` within :data:`FACTOR`.  ``XAX = X`` is held to ``FACTOR * cond`` times the floor:
an SVD-based float64 pseudoinverse is the exact one of a nearby ``A + dA`` (``|dA| ~ eps |A|``), so
``XAX - X = -X dA X ~ cond * eps * |X|`` while the rounded exact answer reaches ``eps * |X|``; no
reading of ``chi(A)^+`` can close that gap (measured: ratio about cond, before and after the fix).  The old top-row reading is kept in
this file to show that the check fails on it (a check that cannot fail proves nothing).
"""
from __future__ import annotations

import numpy as np
import pytest

from dqverify.numeric import EXACT, FLOAT64, QMatrix, penrose_residuals, quaternion_pinv
from dqverify.numeric.qsvd import quaternion_svd

#: the factor allowed over the floor of the rounded exact answer (the issue measured 3-6x)
FACTOR = 20.0
SEED = 1515


def _with_singular_values(m: int, n: int, sigma: np.ndarray, rng: np.random.Generator) -> QMatrix:
    """``U diag(sigma) V^H`` in float64, U and V unitary from the SVD of a random matrix."""
    U, _, _ = quaternion_svd(QMatrix(rng.standard_normal((4, m, m)), FLOAT64))
    V, _, _ = quaternion_svd(QMatrix(rng.standard_normal((4, n, n)), FLOAT64))
    S = np.zeros((4, m, n))
    S[0, np.arange(sigma.size), np.arange(sigma.size)] = sigma
    return U @ QMatrix(S, FLOAT64) @ V.H


def _top_row_pinv(A: QMatrix) -> QMatrix:
    """The pre-fix reading: the top block row of chi(A)^+ only."""
    chi = A.complex_adjoint()
    u, s, vh = np.linalg.svd(chi, full_matrices=False)
    cut = FLOAT64.rank_cutoff(s[0], chi.shape)
    inv = np.where(s > cut, 1.0 / np.where(s > 0, s, 1.0), 0.0)
    p = (vh.conj().T * inv) @ u.conj().T
    n, m = p.shape[0] // 2, p.shape[1] // 2
    z1, z2 = p[:n, :m], p[:n, m:]
    return QMatrix(np.stack([z1.real, z1.imag, z2.real, z2.imag]), FLOAT64)


def _exact_residuals(A: QMatrix, X: QMatrix) -> np.ndarray:
    """The four Penrose residuals of float64 (A, X), evaluated exactly (no rounding in the check)."""
    return np.array(penrose_residuals(A.to_tier(EXACT), X.to_tier(EXACT)))


def _case(cond: float, m: int, n: int, rank: int, seed: int):
    rng = np.random.default_rng(seed)
    sigma = np.logspace(0.0, -np.log10(cond), rank)
    A = _with_singular_values(m, n, sigma, rng)
    exact = quaternion_pinv(A.to_tier(EXACT))            # the exact pseudoinverse of the float64 input
    floor = _exact_residuals(A, exact.to_tier(FLOAT64))  # what its rounding to float64 achieves
    return A, floor


SHAPES = [(5, 3, 3), (4, 4, 4), (3, 5, 3)]               # (m, n, rank): tall, square, wide; full rank
# (a rank-deficient float64 input is not: its rounding has a tiny last singular value, and the
# exact pseudoinverse of that rounding is huge, so it is no floor to compare with)


@pytest.mark.parametrize("cond", [1e4, 1e8, 1e12])
@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: "x".join(map(str, s)))
def test_penrose_conditions_within_the_rounded_exact_floor(cond, shape):
    m, n, rank = shape
    A, floor = _case(cond, m, n, rank, SEED + int(np.log10(cond)) + 10 * m + n)
    got = _exact_residuals(A, quaternion_pinv(A))
    # a floor of exactly 0 (a lucky rounding) gets the size of one rounding of the largest term
    tiny = 4 * FLOAT64.eps
    bound = FACTOR * np.maximum(floor, tiny) * np.array([1.0, cond, 1.0, 1.0])
    assert np.all(got <= bound), f"cond {cond:g}, shape {shape}: residuals {got} vs floor {floor}"


def test_the_check_fails_on_the_top_row_reading():
    """At cond 1e12 the old reading breaks (AX)^H = AX by orders of magnitude more than allowed."""
    m, n, rank = SHAPES[0]
    A, floor = _case(1e12, m, n, rank, SEED + 12 + 10 * m + n)
    old = _exact_residuals(A, _top_row_pinv(A))
    new = _exact_residuals(A, quaternion_pinv(A))
    assert old[2] > 1e3 * FACTOR * max(floor[2], 4 * FLOAT64.eps)
    assert new[2] <= FACTOR * max(floor[2], 4 * FLOAT64.eps)
