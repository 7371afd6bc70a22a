"""Finite models of standard dual quaternion optimization (paper sdqo, Sections 3-4).

Propositions about SDQO (15)-(21) are order-theoretic: they use only that a standard
function's standard part depends on the standard part x of the variable, and the total order
of dual numbers (Section 2.1).  A finite model keeps exactly that structure: the variable is a
pair (x, x_d) from finite sets, every function is a table ``value(x) + eps value_d(x, x_d)``,
and dual numbers compare lexicographically (which *is* the paper's total order), so global
optima can be found by enumeration.  One inequality and one equality constraint are enough to
exercise every index set in the statements.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import product

import numpy as np

__all__ = ["FiniteSDQO", "random_model"]


@dataclass(frozen=True)
class FiniteSDQO:
    """A finite SDQO (15): standard parts ``xs``, dual parts ``xds``; each function is a table of its
    standard part (of x only) and its dual part (of (x, x_d)), compared in the total order of dual numbers."""
    xs: tuple[int, ...]
    xds: tuple[int, ...]
    f: dict          # x -> int (standard part), standard because it ignores x_d
    f_d: dict        # (x, x_d) -> int
    g: dict
    g_d: dict
    h: dict
    h_d: dict

    def value(self, table, table_d, x, xd) -> tuple[int, int]:
        return (table[x], table_d[(x, xd)])

    def feasible(self, x, xd) -> bool:
        """SDQO (15): g^(x^) <= 0 and h^(x^) = 0 in the total order of dual numbers."""
        return self.value(self.g, self.g_d, x, xd) <= (0, 0) and self.value(self.h, self.h_d, x, xd) == (0, 0)

    def sdqo_optima(self) -> list[tuple[int, int]]:
        points = [(x, xd) for x, xd in product(self.xs, self.xds) if self.feasible(x, xd)]
        if not points:
            return []
        best = min(self.value(self.f, self.f_d, x, xd) for x, xd in points)
        return [p for p in points if self.value(self.f, self.f_d, *p) == best]

    def qopi_optima(self) -> list[int]:
        """QOPI (16): min f(x) s.t. g(x) <= 0, h(x) = 0 (standard parts only)."""
        points = [x for x in self.xs if self.g[x] <= 0 and self.h[x] == 0]
        if not points:
            return []
        best = min(self.f[x] for x in points)
        return [x for x in points if self.f[x] == best]

    def dual_problem_optima(self, x: int, dual_equality: bool = True) -> list[int]:
        """QOPII (17) / QOPIII (18) at a fixed standard part x: min f_d(x + eps x_d) over x_d with
        (g)_d <= 0 where g is active and the equality's dual part = 0 (``dual_equality=False`` uses
        the printed (18), whose equality is h_j(x + eps x_d) = h_j(x), the standard part)."""
        def ok(xd):
            if self.g[x] == 0 and self.g_d[(x, xd)] > 0:
                return False
            if dual_equality:
                return self.h_d[(x, xd)] == 0
            return self.h[x] == 0
        points = [xd for xd in self.xds if ok(xd)]
        if not points:
            return []
        best = min(self.f_d[(x, xd)] for xd in points)
        return [xd for xd in points if self.f_d[(x, xd)] == best]

    def two_stage(self) -> list[tuple[int, int]]:
        """Theorem 4.1 for the equality-constrained case: L^I from (20), then (21)."""
        points = [x for x in self.xs if self.h[x] == 0]
        if not points:
            return []
        level = min(self.f[x] for x in points)
        candidates = [(x, xd) for x in points if self.f[x] == level for xd in self.xds if self.h_d[(x, xd)] == 0]
        if not candidates:
            return []
        best = min(self.f_d[c] for c in candidates)
        return [c for c in candidates if self.f_d[c] == best]

    def as_record(self) -> dict:
        def table(t):
            return {str(k): v for k, v in t.items()}
        return {"x": list(self.xs), "x_d": list(self.xds), "f": table(self.f), "f_d": table(self.f_d),
                "g": table(self.g), "g_d": table(self.g_d), "h": table(self.h), "h_d": table(self.h_d)}


def random_model(rng: np.random.Generator, size: int = 3, dual_size: int = 3, equality_only: bool = False) -> FiniteSDQO:
    xs, xds = tuple(range(size)), tuple(range(dual_size))
    pairs = list(product(xs, xds))

    def std(low, high):
        return {x: int(rng.integers(low, high + 1)) for x in xs}

    def dual(low, high):
        return {p: int(rng.integers(low, high + 1)) for p in pairs}

    g = {x: -1 for x in xs} if equality_only else std(-1, 1)
    g_d = {p: 0 for p in pairs} if equality_only else dual(-1, 1)
    h = {x: 0 if rng.integers(0, 3) else 1 for x in xs}          # the equality holds for most x
    return FiniteSDQO(xs, xds, std(0, 3), dual(-2, 2), g, g_d, h, dual(-1, 1))
