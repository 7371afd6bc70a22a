"""An outsider's implementation of every corpus family, written from the corpus README alone.

numpy only; nothing from dqverify.  Each problem is brute-forced: the real matrix of the linear
map is built column by column from unit unknowns and solved with ``numpy.linalg.pinv``.  Arrays
are in the README's JSON layout: a (dual) quaternion matrix is ``(rows, columns, components)``.
``tests/test_oracle_readme.py`` writes its answers as a candidate and grades them.
"""
from __future__ import annotations

from fractions import Fraction

import numpy as np


def value(v: dict) -> np.ndarray:
    """A vector value as floats, from its 50-digit decimals."""
    return np.vectorize(lambda s: float(Fraction(s)), otypes=[float])(np.asarray(v["decimal"], dtype=object))


# --- the algebra, from "Definitions" ------------------------------------------------------------------
def qmul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Quaternion matrix product of (m, k, 4) and (k, n, 4): i^2 = j^2 = k^2 = ijk = -1."""
    P = [p[..., c] for c in range(4)]
    Q = [q[..., c] for c in range(4)]
    return np.stack([P[0] @ Q[0] - P[1] @ Q[1] - P[2] @ Q[2] - P[3] @ Q[3],
                     P[0] @ Q[1] + P[1] @ Q[0] + P[2] @ Q[3] - P[3] @ Q[2],
                     P[0] @ Q[2] - P[1] @ Q[3] + P[2] @ Q[0] + P[3] @ Q[1],
                     P[0] @ Q[3] + P[1] @ Q[2] - P[2] @ Q[1] + P[3] @ Q[0]], axis=-1)


def mul(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """(a + b eps)(c + d eps) = ac + (ad + bc) eps, for 8-component matrices; 4 components: qmul."""
    if x.shape[-1] == 4:
        return qmul(x, z)
    st = qmul(x[..., :4], z[..., :4])
    du = qmul(x[..., :4], z[..., 4:]) + qmul(x[..., 4:], z[..., :4])
    return np.concatenate([st, du], axis=-1)


def H(x: np.ndarray) -> np.ndarray:
    signs = np.array([1, -1, -1, -1] * (x.shape[-1] // 4), dtype=float)
    return np.transpose(x, (1, 0, 2)) * signs


def R(q: np.ndarray) -> np.ndarray:
    """4m x 4n: [[Q0, -Q1, -Q2, -Q3], [Q1, Q0, -Q3, Q2], [Q2, Q3, Q0, -Q1], [Q3, -Q2, Q1, Q0]]."""
    Q0, Q1, Q2, Q3 = (q[..., c] for c in range(4))
    return np.block([[Q0, -Q1, -Q2, -Q3], [Q1, Q0, -Q3, Q2], [Q2, Q3, Q0, -Q1], [Q3, -Q2, Q1, Q0]])


def psi(x: np.ndarray) -> np.ndarray:
    st, du = R(x[..., :4]), R(x[..., 4:])
    return np.block([[st, np.zeros_like(st)], [du, st]])


def psi_c(x: np.ndarray) -> np.ndarray:
    return np.concatenate([x[..., c] for c in range(x.shape[-1])], axis=0)


def map_matrix(shapes, apply) -> np.ndarray:
    """The real matrix of a linear map of (dual quaternion) matrix unknowns of the given shapes."""
    sizes = [int(np.prod(s)) for s in shapes]
    columns = []
    for k in range(sum(sizes)):
        z = np.zeros(sum(sizes))
        z[k] = 1.0
        columns.append(apply(*split(z, shapes)).ravel())
    return np.array(columns).T


def split(z, shapes):
    out, start = [], 0
    for s in shapes:
        size = int(np.prod(s))
        out.append(z[start:start + size].reshape(s))
        start += size
    return out


def herm(x: np.ndarray) -> np.ndarray:
    return (x + H(x)) / 2


# --- the families, from "The families" ---------------------------------------------------------------------
def solve(vector: dict) -> dict[str, np.ndarray]:
    op, inp = vector["operation"], {k: value(v) for k, v in vector["inputs"].items()}
    if op in ("axyb", "axyb-hermitian"):
        A, B, C = inp["A"], inp["B"], inp["C"]
        m, n, p = A.shape[0], A.shape[1], B.shape[1]
        shapes = [(n, p, 8), (m, n, 8)]
        wrap = herm if op == "axyb-hermitian" else (lambda x: x)
        M = map_matrix(shapes, lambda X, Y: mul(A, wrap(X)) - mul(wrap(Y), B))
        z = np.linalg.pinv(M) @ C.ravel()
        X, Y = (wrap(u) for u in split(z, shapes))
        out = {"X": X, "Y": Y}
        if "residual_FR" in vector["outputs"]:
            out["residual_FR"] = np.sqrt(np.sum((mul(A, X) - mul(Y, B) - C) ** 2))   # the norm, not squared
        return out
    if op == "dqsys":
        A, B, C, D = (inp.get(k) for k in "ABCD")
        n = A.shape[1] if A is not None else D.shape[0]
        k = B.shape[1] if B is not None else C.shape[0]

        def apply(X):
            parts = ([mul(A, X).ravel()] if A is not None else []) + ([mul(X, C).ravel()] if C is not None else [])
            return np.concatenate(parts)

        rhs = np.concatenate(([B.ravel()] if B is not None else []) + ([D.ravel()] if D is not None else []))
        X, = split(np.linalg.pinv(map_matrix([(n, k, 8)], apply)) @ rhs, [(n, k, 8)])
        return {"X": X}
    if op == "products":
        X, Z = inp["X"], inp["Z"]
        out = {"XZ": mul(X, Z), "XH": H(X)}
        if X.shape[-1] == 8:
            out["psi_X"], out["psi_c_X"] = psi(X), psi_c(X)
        else:
            out["R_X"] = R(X)
        return out
    if op == "qrank-pinv":
        A = inp["A"]
        m, n = A.shape[:2]
        RA = R(A)
        rank = np.linalg.matrix_rank(RA) // 4
        Rp = np.linalg.pinv(RA, rcond=1e-13)                 # 4n x 4m; its first block column is A^+
        pinv = np.stack([Rp[c * n:(c + 1) * n, :m] for c in range(4)], axis=-1)
        return {"rank": np.asarray(rank), "pinv": pinv}
    if op == "dq-eig":
        A = inp["A"]
        w, V = np.linalg.eigh(R(A[..., :4]))
        RI = R(A[..., 4:])
        pairs, i = [], 0
        while i < len(w):
            j = i
            while j < len(w) and w[j] - w[i] < 1e-6 * max(1.0, abs(w[i])):
                j += 1
            Q = V[:, i:j]
            duals = np.linalg.eigvalsh(Q.T @ RI @ Q)[::4]     # each dual part 4 times
            pairs += [(float(np.mean(w[i:j])), float(d)) for d in duals]
            i = j
        pairs.sort(reverse=True)
        return {"eigenvalues": np.array(pairs).T}
    if op in ("handeye-axxb", "handeye-axyb"):
        As, Bs = inp["A"], inp["B"]
        if op == "handeye-axxb":
            M = map_matrix([(4, 4)], lambda X: np.concatenate([(a @ X - X @ b).ravel() for a, b in zip(As, Bs)]))
        else:
            M = map_matrix([(4, 4), (4, 4)], lambda X, Y: np.concatenate([(a @ X - Y @ b).ravel()
                                                                           for a, b in zip(As, Bs)]))
        z = np.linalg.svd(M)[2][-1]                           # the null space is one line
        parts = split(z, [(4, 4)] * (M.shape[1] // 16))
        scale = parts[0][3, 3]
        out = {"X": parts[0] / scale}
        if len(parts) == 2:
            out["Y"] = parts[1] / scale
        return out
    if op.startswith(("dq-exp", "dq-log")):                   # the dq-exp-log family, from its closed forms
        x = inp["x"][0, 0]
        a, b = x[:4], x[4:]
        alpha = np.linalg.norm(a[1:])
        u = np.concatenate([[0.0], a[1:] / alpha]) if alpha else np.zeros(4)
        if op.startswith("dq-exp"):
            ea = np.concatenate([[np.cos(alpha)], np.sin(alpha) * u[1:]])
            if op == "dq-exp-decoupled" or not alpha:
                dual = qmul(b[None, None], ea[None, None])[0, 0]
            else:
                par = np.concatenate([[b[0]], (b[1:] @ u[1:]) * u[1:]])
                dual = qmul(par[None, None], ea[None, None])[0, 0] + np.sin(alpha) / alpha * (b - par)
            return {"exp": np.concatenate([ea, dual])[None, None]}
        angle = np.arctan2(alpha, a[0])
        conj = a * [1, -1, -1, -1]
        if op == "dq-log-decoupled" or not alpha:
            dual = qmul(b[None, None], conj[None, None])[0, 0]
        else:
            par = np.concatenate([[b[0]], (b[1:] @ u[1:]) * u[1:]])
            dual = qmul(par[None, None], conj[None, None])[0, 0] + angle / np.sin(angle) * (b - par)
        return {"log": np.concatenate([angle * u, dual])[None, None]}
    raise ValueError(f"unknown operation {op}")
