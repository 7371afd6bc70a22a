"""Certified bounds on how far a least-squares / minimal-norm solution moves when the inputs move.

Used for the papers' examples, whose inputs are printed to 2 decimals: every input entry may
be off by up to ``radius`` (0.005).  The system matrix ``M`` and right-hand side ``c`` are
affine in the inputs, so with the saddle-point form

    full row rank (minimal norm):    [[I, M^T], [M, 0]] (x; l) = (0; c)
    full column rank (least squares): [[I, M], [M^T, 0]] (r; x) = (c; 0)

written ``K s = q``, a perturbation ``delta`` (``|delta_i| <= radius``) gives
``K(delta) = K0 + sum delta_i K_i`` and ``q(delta) = q0 + sum delta_i q_i``.  The exact
solution moves by ``e`` with ``K(delta) e = -(sum delta_i (K_i s0 - q_i))``, hence

    |e1_k| <= radius * sum_i |(K0^-1 (K_i s0 - q_i))_k|                       (first order)
    |e_k - e1_k| <= ||row_k(K0^-1)||_2 * d * ||e||_2,
    ||e||_2 <= ||e1||_2 / (1 - ||K0^-1||_2 d),   with ||K(delta) - K0||_2 <= d

where ``d`` is supplied by the caller from the structure of the problem (for AX - YB = C,
:func:`numeric.axyb.perturbation_norm_bound`), and ``||K0^-1||_2 d < 1`` is required.

``s0`` is exact; ``K0^-1`` and the sums are arb enclosures whose upper bounds are taken, so
the bound is rigorous, and ``g < 1`` also proves that ``K(delta)`` stays nonsingular (the
rank of ``M`` cannot drop) across the whole box.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Callable

import math

import flint
import numpy as np

from .matrices import DQMatrix
from .tiers import EXACT, BallTier, to_fraction


def sqrt_upper(value: Fraction) -> Fraction:
    """A rational upper bound of sqrt(value)."""
    root = Fraction(math.isqrt(value.numerator * 10**12 // value.denominator + 1) + 1, 10**6)
    assert root * root >= value
    return root


def _spectral_norm_upper(matrix: flint.arb_mat, squarings: int = 5) -> Fraction:
    """Upper bound of ||S||_2 for a symmetric S: ||S||_2 <= ||S^(2^k)||_F^(1 / 2^k)."""
    power = matrix
    for _ in range(squarings):
        power = power * power
    size = matrix.nrows()
    frob2 = sum((_upper_abs(power[i, j]) ** 2 for i in range(size) for j in range(size)), Fraction(0))
    exponent = 2 ** (squarings + 1)
    candidate = Fraction(float(frob2) ** (1.0 / exponent) * (1 + 1e-9) + 1e-12)
    while candidate ** exponent < frob2:          # verify exactly; floats only propose
        candidate *= Fraction(1001, 1000)
    return candidate


def _upper_abs(value: flint.arb) -> Fraction:
    """A rational upper bound of |value| over the ball."""
    return abs(to_fraction(value)) + to_fraction(value.rad())

__all__ = ["PerturbationBound", "certified_perturbation_bound", "sqrt_upper"]


@dataclass(frozen=True)
class PerturbationBound:
    """``solution`` (exact, at the printed inputs) and ``bound[k]``: a rigorous upper bound of
    ``|x_k(perturbed) - x_k|`` over every input perturbation of at most ``radius`` per entry."""

    solution: np.ndarray
    bound: list[Fraction]
    first_order: list[Fraction]
    contraction: Fraction
    form: str
    parameters: int


def _saddle(M: np.ndarray, c: np.ndarray, form: str) -> tuple[np.ndarray, np.ndarray]:
    rows, cols = M.shape
    if form == "minimal norm":
        K = EXACT.zeros((cols + rows, cols + rows))
        K[:cols, :cols] = EXACT.identity(cols)
        K[:cols, cols:] = M.T
        K[cols:, :cols] = M
        q = EXACT.zeros((cols + rows, 1))
        q[cols:] = c
    else:
        K = EXACT.zeros((rows + cols, rows + cols))
        K[:rows, :rows] = EXACT.identity(rows)
        K[:rows, rows:] = M
        K[rows:, :rows] = M.T
        q = EXACT.zeros((rows + cols, 1))
        q[:rows] = c
    return K, q


def _unknown_slice(M: np.ndarray, form: str) -> slice:
    rows, cols = M.shape
    return slice(0, cols) if form == "minimal norm" else slice(rows, rows + cols)


def certified_perturbation_bound(
    build: Callable[[dict[str, DQMatrix]], tuple[np.ndarray, np.ndarray]],
    inputs: dict[str, DQMatrix],
    radius: Fraction | str,
    matrix_perturbation_norm: Fraction,
    prec: int = 128,
) -> PerturbationBound:
    """Rigorous per-entry bound on the movement of ``M^+ c`` for inputs within ``radius``.

    ``build(inputs)`` returns the exact ``(M, c)``; it must be affine in the input entries
    (true for the real representation of AX - YB = C).  ``M`` must have full row or full
    column rank at the printed inputs; the bound proves it keeps that rank over the box.
    """
    radius = to_fraction(radius)
    M0, c0 = build(inputs)
    rank = EXACT.rank(M0)
    rows, cols = M0.shape
    if rank == rows:
        form = "minimal norm"
    elif rank == cols:
        form = "least squares"
    else:
        raise ArithmeticError(f"M is {rows}x{cols} of rank {rank}: neither full row nor full column rank, so the "
                              "solution need not depend continuously on the inputs")
    K0, q0 = _saddle(M0, c0, form)
    s0 = EXACT.to_flint(K0).solve(EXACT.to_flint(q0))
    zero_inputs = {name: DQMatrix.zeros(*X.shape, EXACT) for name, X in inputs.items()}
    Kz, qz = _saddle(*build(zero_inputs), form)

    size = K0.shape[0]
    ball = BallTier(prec)
    with ball.context():
        inverse = flint.arb_mat(EXACT.to_flint(K0)).inv()          # certified enclosure of K0^-1
        s0_ball = flint.arb_mat(s0)
        moved = [Fraction(0)] * size                                # sum_i |K0^-1 (K_i s0 - q_i)|
        count = 0
        for name, X in inputs.items():
            for index in np.ndindex(X.data.shape):
                unit = dict(zero_inputs)
                data = EXACT.zeros(X.data.shape)
                data[index] = flint.fmpq(1)
                unit[name] = DQMatrix(data, EXACT)
                K1, q1 = _saddle(*build(unit), form)
                Ki = flint.arb_mat(EXACT.to_flint(K1 - Kz))      # affine: the coefficient of this entry
                qi = flint.arb_mat(EXACT.to_flint(q1 - qz))
                w = inverse * (Ki * s0_ball - qi)
                for r in range(size):
                    moved[r] += _upper_abs(w[r, 0])
                count += 1
        inverse_norm = _spectral_norm_upper(inverse)
        row_norms = [sqrt_upper(sum((_upper_abs(inverse[r, j]) ** 2 for j in range(size)), Fraction(0)))
                     for r in range(size)]
    contraction = inverse_norm * to_fraction(matrix_perturbation_norm)
    if contraction >= 1:
        raise ArithmeticError(f"perturbations of {radius} may change the rank (||K0^-1|| ||dK|| <= "
                              f"{float(contraction):.3g} is not < 1)")
    first_all = [radius * v for v in moved]
    e1_norm = sqrt_upper(sum((f * f for f in first_all), Fraction(0)))
    e_norm = e1_norm / (1 - contraction)
    unknowns = _unknown_slice(M0, form)
    first = first_all[unknowns]
    d = to_fraction(matrix_perturbation_norm)
    bound = [first_all[k] + row_norms[k] * d * e_norm for k in range(unknowns.start, unknowns.stop)]
    solution = EXACT.from_flint(s0)[unknowns]
    return PerturbationBound(solution, bound, first, contraction, form, count)
