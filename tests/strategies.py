"""Bounded Hypothesis strategies: small integers for exact checks, deliberate rank deficiency."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from dqverify.numeric import EXACT, DQMatrix, QMatrix

small_ints = st.integers(min_value=-3, max_value=3)


@st.composite
def integer_arrays(draw, ncomp: int, m: int, n: int):
    flat = draw(st.lists(small_ints, min_size=ncomp * m * n, max_size=ncomp * m * n))
    return np.array(flat, dtype=object).reshape(ncomp, m, n)


@st.composite
def quaternion_matrices(draw, max_size: int = 3, m: int | None = None, n: int | None = None):
    m = draw(st.integers(1, max_size)) if m is None else m
    n = draw(st.integers(1, max_size)) if n is None else n
    return QMatrix(EXACT.asarray(draw(integer_arrays(4, m, n))), EXACT)


@st.composite
def dq_matrices(draw, m: int, n: int):
    return DQMatrix(EXACT.asarray(draw(integer_arrays(8, m, n))), EXACT)


@st.composite
def rank_deficient_quaternion(draw, max_size: int = 4):
    """A = F G with F (m x r), G (r x n) integer quaternion matrices, r < min(m, n) on purpose."""
    m = draw(st.integers(2, max_size))
    n = draw(st.integers(2, max_size))
    r = draw(st.integers(0, min(m, n) - 1))
    if r == 0:
        return QMatrix.zeros(m, n, EXACT), r
    F = draw(quaternion_matrices(m=m, n=r))
    G = draw(quaternion_matrices(m=r, n=n))
    return F @ G, r
