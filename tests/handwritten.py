"""Dual quaternion arithmetic written out by hand over Fractions, for reference values in tests.

Independent of dqverify.conventions and of the project's matrix types: matrices are nested lists
[row][col][8 Fractions] in the component order [st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k].
"""
from __future__ import annotations

from fractions import Fraction

SIGNS = (1, -1, -1, -1, 1, -1, -1, -1)


def qmul(a, b):
    """Hamilton product of (q0, q1, q2, q3) tuples."""
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return (a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0)


def dqmul(a, b):
    """(a_st + a_I eps)(b_st + b_I eps) = a_st b_st + (a_st b_I + a_I b_st) eps, 8 components."""
    st = qmul(a[:4], b[:4])
    dual = [x + y for x, y in zip(qmul(a[:4], b[4:]), qmul(a[4:], b[:4]))]
    return list(st) + dual


def dq_matmul(X, Z):
    """Product of matrices given as nested lists [row][col][8 Fractions]."""
    rows, inner, cols = len(X), len(Z), len(Z[0])
    assert len(X[0]) == inner
    out = []
    for i in range(rows):
        row = []
        for j in range(cols):
            acc = [Fraction(0)] * 8
            for k in range(inner):
                acc = [s + t for s, t in zip(acc, dqmul(X[i][k], Z[k][j]))]
            row.append(acc)
        out.append(row)
    return out


def dq_sub(X, Z):
    return [[[s - t for s, t in zip(x, z)] for x, z in zip(rx, rz)] for rx, rz in zip(X, Z)]


def entries(M) -> list:
    """A DQMatrix as nested lists of Fractions."""
    m, n = M.shape
    lists = M.to_fraction_lists()          # [component][row][col]
    return [[[Fraction(lists[c][i][j]) for c in range(8)] for j in range(n)] for i in range(m)]


def conj_transpose(X):
    return [[[s * v for s, v in zip(SIGNS, X[j][i])] for j in range(len(X))] for i in range(len(X[0]))]


def squared_norm(R) -> Fraction:
    return sum((v * v for row in R for entry in row for v in entry), Fraction(0))


def fractions_of(matrix_json: list) -> list:
    return [[[Fraction(v) for v in entry] for entry in row] for row in matrix_json]
