"""Reusable kinds of checks: symbolic identities over size grids, and exact sampling.

A symbolic identity check expands ``lhs - rhs`` for generic symbols at every size in a
grid; it PROVES the identity for exactly those sizes.  When a difference does not vanish,
it looks for a small integer instance where it does not vanish either, so the
counterexample can be replayed with plain numbers.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable, Sequence

import numpy as np
import sympy

from .model import CheckContext, CheckResult

__all__ = [
    "SymbolicCase",
    "symbolic_identity_check",
    "sampled_check",
    "size_grid",
    "Tally",
    "entries_of",
]


def size_grid(values: Sequence[int], arity: int) -> list[tuple[int, ...]]:
    """Every tuple of ``arity`` sizes taken from ``values``."""
    return list(itertools.product(values, repeat=arity))


def _as_matrix(value: Any) -> sympy.ImmutableMatrix:
    """A sympy matrix view of a side: DQ/Q matrices become their stacked components."""
    if hasattr(value, "components"):
        return sympy.ImmutableMatrix(sympy.Matrix.vstack(*value.components))
    if isinstance(value, sympy.MatrixBase):
        return sympy.ImmutableMatrix(value)
    return sympy.ImmutableMatrix([[value]])


def entries_of(value: Any) -> Any:
    """JSON-ready exact value of an instantiated input: nested rows of component lists."""
    if hasattr(value, "components"):
        comps = value.components
        rows, cols = comps[0].shape
        return [[[str(sympy.nsimplify(c[i, j])) for c in comps] for j in range(cols)] for i in range(rows)]
    if isinstance(value, sympy.MatrixBase):
        return [[str(value[i, j]) for j in range(value.shape[1])] for i in range(value.shape[0])]
    return str(value)


@dataclass(frozen=True)
class SymbolicCase:
    """Generic inputs by name, and the sides ``(label, lhs, rhs)`` that must agree."""

    inputs: dict[str, Any]
    sides: list[tuple[str, Any, Any]]


def _nonzero_entry(difference: sympy.ImmutableMatrix) -> tuple[int, int, sympy.Expr] | None:
    for (i, j), value in np.ndenumerate(np.array(difference.tolist(), dtype=object)):
        expanded = sympy.expand(value)
        if expanded != 0:
            return i, j, expanded
    return None


def _integer_instance(case: SymbolicCase, label: str, lhs: Any, rhs: Any, rng: np.random.Generator,
                      tries: int = 60) -> dict | None:
    symbols: set[sympy.Symbol] = set()
    for value in case.inputs.values():
        symbols |= value.free_symbols
    ordered = sorted(symbols, key=lambda s: s.name)
    difference = _as_matrix(lhs) - _as_matrix(rhs)
    for _ in range(tries):
        values = {s: int(v) for s, v in zip(ordered, rng.integers(-3, 4, size=len(ordered)))}
        evaluated = difference.subs(values)
        if any(sympy.expand(x) != 0 for x in evaluated):
            return {
                "identity": label,
                "inputs": {name: entries_of(value.subs(values)) for name, value in case.inputs.items()},
                "lhs": entries_of(_as_matrix(lhs).subs(values)),
                "rhs": entries_of(_as_matrix(rhs).subs(values)),
                "note": "inputs are exact integers; entries list components in convention order ([1, i, j, k] for quaternions, [st.1, st.i, st.j, st.k, I.1, I.i, I.j, I.k] for dual quaternions)",
            }
    return None


def symbolic_identity_check(
    build: Callable[[tuple[int, ...]], SymbolicCase],
    full_sizes: Sequence[tuple[int, ...]],
    quick_sizes: Sequence[tuple[int, ...]],
    size_names: str,
    label: str,
) -> Callable[[CheckContext], CheckResult]:
    """Check that every side of ``build(sizes)`` agrees for generic symbols at every size."""

    def run(context: CheckContext) -> CheckResult:
        grid = list(quick_sizes if context.quick else full_sizes)
        values = sorted({v for sizes in grid for v in sizes})
        if values:
            scope = f"PROVED with generic real symbols for every ({size_names}) in a grid of {len(grid)} " \
                    f"size tuples over {{{', '.join(map(str, values))}}}"
        else:
            scope = "PROVED with generic real symbols (the statement has no size parameter)"
        checked = 0
        for sizes in grid:
            case = build(tuple(sizes))
            for side_label, lhs, rhs in case.sides:
                lhs_m, rhs_m = _as_matrix(lhs), _as_matrix(rhs)
                if lhs_m.shape != rhs_m.shape:
                    counter = {"identity": side_label, "sizes": list(sizes),
                               "shapes": [list(lhs_m.shape), list(rhs_m.shape)],
                               "note": "the two sides do not even have the same shape"}
                    return CheckResult("refuted", scope, "symbolic", {"sizes_checked": checked},
                                       counter, checked, f"{side_label}: shapes differ at {size_names}={sizes}")
                found = _nonzero_entry(lhs_m - rhs_m)
                if found is not None:
                    i, j, expr = found
                    rng = context.rng(label, side_label, str(sizes))
                    counter = _integer_instance(case, side_label, lhs, rhs, rng) or {"identity": side_label}
                    counter.update({"sizes": list(sizes), "size_names": size_names,
                                    "generic_difference_entry": [i, j, str(expr)[:400]],
                                    "seed": context.derived_seed(label, side_label, str(sizes))})
                    return CheckResult("refuted", scope, "symbolic", {"sizes_checked": checked}, counter, checked,
                                       f"{side_label} fails at {size_names} = {tuple(sizes)}")
            checked += 1
        return CheckResult("proved", scope, "symbolic",
                           {"sizes": [list(s) for s in grid], "identities": [s[0] for s in build(tuple(grid[0])).sides]},
                           None, checked)

    return run


@dataclass
class Tally:
    """Counts per kind of sampled instance (every check records how many of each it ran)."""

    counts: dict[str, int] = field(default_factory=dict)

    def add(self, kind: str) -> None:
        self.counts[kind] = self.counts.get(kind, 0) + 1


def sampled_check(
    sample: Callable[[np.random.Generator, Tally], dict | None],
    full_count: int,
    quick_count: int,
    method: str,
    label: str,
    describe: str,
    required_kinds: Sequence[str] = (),
) -> Callable[[CheckContext], CheckResult]:
    """Run ``sample`` on independent seeded instances.

    ``sample`` returns ``None`` when the instance agrees with the claim, or a
    counterexample dict.  It records in the tally what kind of instance it built; if a kind
    named in ``required_kinds`` never occurs, the check is VACUOUS for that part.
    """

    def run(context: CheckContext) -> CheckResult:
        count = quick_count if context.quick else full_count
        tally = Tally()
        base = context.derived_seed(label)
        scope = f"{count} seeded instances ({describe}), base seed {base}"
        for index in range(count):
            rng = np.random.default_rng([base, index])
            counter = sample(rng, tally)
            if counter is not None:
                counter = dict(counter)
                counter.update({"seed": [base, index]})
                what = counter.get("part", "the statement fails")
                return CheckResult("refuted", scope, method, {"counts": dict(tally.counts)}, counter, index + 1,
                                   f"{what} (seeded instance {index})")
        missing = [k for k in required_kinds if tally.counts.get(k, 0) == 0]
        evidence = {"counts": dict(tally.counts), "base_seed": base}
        if missing:
            return CheckResult("vacuous", scope, method, evidence, None, count,
                               f"no instance of kind {', '.join(missing)}")
        return CheckResult("confirmed", scope + "; counts " + ", ".join(f"{k}: {v}" for k, v in sorted(tally.counts.items())),
                           method, evidence, None, count)

    return run


def fraction_rows(array: np.ndarray) -> list:
    """Nested lists of exact strings for a 2-D array of exact numbers."""
    from numeric.tiers import to_fraction

    return [[str(to_fraction(v)) for v in row] for row in array]


def as_fraction(value: Any) -> Fraction:
    from numeric.tiers import to_fraction

    return to_fraction(value)
