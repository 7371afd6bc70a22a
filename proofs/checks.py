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
    "PAIR_CASES",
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


def _free_symbols(case: SymbolicCase) -> list[sympy.Symbol]:
    symbols: set[sympy.Symbol] = set()
    for value in case.inputs.values():
        symbols |= value.free_symbols
    return sorted(symbols, key=lambda s: s.name)


def _instance_at(case: SymbolicCase, label: str, lhs: Any, rhs: Any, values: dict) -> dict | None:
    """The counterexample record at the integer point ``values``, or ``None`` if the sides agree there."""
    difference = _as_matrix(lhs) - _as_matrix(rhs)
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


def _integer_instance(case: SymbolicCase, label: str, lhs: Any, rhs: Any, rng: np.random.Generator,
                      tries: int = 60) -> dict | None:
    ordered = _free_symbols(case)
    for _ in range(tries):
        values = {s: int(v) for s, v in zip(ordered, rng.integers(-3, 4, size=len(ordered)))}
        found = _instance_at(case, label, lhs, rhs, values)
        if found is not None:
            return found
    return None


def _values_from_inputs(case: SymbolicCase, inputs: Any) -> dict | None:
    """Recover the integer point from stored ``inputs`` (the output of :func:`entries_of`).

    Every generic entry that is a plain symbol takes the stored value; entries that are
    expressions must then evaluate to what was stored.  ``None`` when the stored inputs do
    not fit the generic ones (then the caller re-searches with the stored seed).
    """
    if not isinstance(inputs, dict):
        return None
    values: dict = {}
    pending: list[tuple[sympy.Expr, sympy.Expr]] = []

    def take(generic: Any, stored: Any) -> None:
        number = sympy.Rational(str(stored))
        if isinstance(generic, sympy.Symbol):
            if values.setdefault(generic, number) != number:
                raise ValueError("inconsistent stored inputs")
        else:
            pending.append((sympy.sympify(generic), number))

    try:
        for name, value in case.inputs.items():
            stored = inputs[name]
            if hasattr(value, "components"):
                comps = value.components
                rows, cols = comps[0].shape
                for i in range(rows):
                    for j in range(cols):
                        for c, comp in enumerate(comps):
                            take(comp[i, j], stored[i][j][c])
            elif isinstance(value, sympy.MatrixBase):
                for i in range(value.shape[0]):
                    for j in range(value.shape[1]):
                        take(value[i, j], stored[i][j])
            else:
                take(value, stored)
    except (KeyError, IndexError, TypeError, ValueError, sympy.SympifyError):
        return None
    if set(_free_symbols(case)) - set(values):
        return None
    if any(sympy.expand(generic.subs(values) - number) != 0 for generic, number in pending):
        return None
    return values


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

    def replay(counterexample: dict) -> CheckResult:
        """Rebuild the case at the stored sizes and re-evaluate the stored identity.

        With stored integer ``inputs`` the sides are evaluated at exactly that point; if the
        inputs cannot be matched, the integer search is repeated with the stored ``seed``
        (it is deterministic); without either, the generic difference is expanded again.
        """
        sizes, identity = _replay_fields(counterexample, size_names)
        case = build(sizes)
        sides = {side_label: (lhs, rhs) for side_label, lhs, rhs in case.sides}
        if identity not in sides:
            raise ValueError(f"the check has no identity {identity!r} at {size_names} = {sizes}")
        lhs, rhs = sides[identity]
        scope = f"replay of {identity!r} at ({size_names}) = {sizes}"
        lhs_m, rhs_m = _as_matrix(lhs), _as_matrix(rhs)
        base = {"sizes": list(sizes), "size_names": size_names}
        if lhs_m.shape != rhs_m.shape:
            counter = {"identity": identity, **base, "shapes": [list(lhs_m.shape), list(rhs_m.shape)],
                       "note": "the two sides do not even have the same shape"}
            return CheckResult("refuted", scope + ", shapes compared", "symbolic", {}, counter, 1,
                               f"{identity}: shapes differ at {size_names}={sizes}")
        how = "generic symbols"
        counter = None
        values = _values_from_inputs(case, counterexample.get("inputs")) if "inputs" in counterexample else None
        if values is not None:
            how = "the stored integer inputs"
            counter = _instance_at(case, identity, lhs, rhs, values)
        elif isinstance(counterexample.get("seed"), int) and not isinstance(counterexample.get("seed"), bool) \
                and counterexample["seed"] >= 0 and "inputs" in counterexample:
            how = f"an integer search with the stored seed {counterexample['seed']}"
            counter = _integer_instance(case, identity, lhs, rhs, np.random.default_rng(counterexample["seed"]))
        else:
            found = _nonzero_entry(lhs_m - rhs_m)
            if found is not None:
                i, j, expr = found
                counter = {"identity": identity, "generic_difference_entry": [i, j, str(expr)[:400]]}
        scope = f"{scope} with {how}"
        if counter is None:
            return CheckResult("proved", scope, "symbolic", {"replayed": how}, None, 1)
        counter.update(base)
        if "seed" in counterexample:
            counter["seed"] = counterexample["seed"]
        return CheckResult("refuted", scope, "symbolic", {"replayed": how}, counter, 1,
                           f"{identity} fails at {size_names} = {sizes}")

    replay.kind = "symbolic"
    run.replay = replay
    return run


def _replay_fields(counterexample: Any, size_names: str) -> tuple[tuple[int, ...], str]:
    if not isinstance(counterexample, dict):
        raise ValueError("a counterexample is a JSON object")
    sizes = counterexample.get("sizes")
    if not isinstance(sizes, list) or not all(isinstance(v, int) and not isinstance(v, bool) and 0 < v <= 12
                                              for v in sizes):
        raise ValueError(f"the counterexample has no valid \"sizes\" ({size_names}): need a list of small positive integers")
    identity = counterexample.get("identity")
    if not isinstance(identity, str):
        raise ValueError("the counterexample does not name its \"identity\"")
    return tuple(sizes), identity


#: The four ways the two sides of a pair "P <=> Q" can come out on one instance.
PAIR_CASES = ("both hold", "both fail", "only the left side holds", "only the right side holds")


@dataclass
class Tally:
    """Counts per kind of sampled instance (every check records how many of each it ran).

    ``index`` is the number of the instance being built (0, 1, ...).  :func:`sampled_check` sets it
    before each call of the sampler, and a replay sets it to the stored index, so a sampler that
    chooses its kind of instance by :meth:`cycle` (a function of the index alone) rebuilds the
    same instance on replay.  ``pairs`` records both sides of every equivalence "P <=> Q" that
    the sampler tested (:meth:`pair`).

    >>> tally = Tally(index=4)
    >>> tally.cycle(("consistent", "inconsistent"))
    'consistent'
    >>> tally.pair("P <=> Q", True, True), tally.pair("P <=> Q", False, False)
    (True, True)
    >>> tally.uncovered()
    []
    >>> Tally(pairs={"P <=> Q": {"both hold": 3}}).uncovered()
    ['P <=> Q: the left side was never seen false, the right side was never seen false']
    """

    counts: dict[str, int] = field(default_factory=dict)
    index: int = 0
    pairs: dict[str, dict[str, int]] = field(default_factory=dict)

    def add(self, kind: str) -> None:
        self.counts[kind] = self.counts.get(kind, 0) + 1

    def cycle(self, kinds: Sequence[Any]) -> Any:
        """``kinds[index % len(kinds)]``: the kind of this instance, the same on a replay."""
        return kinds[self.index % len(kinds)]

    def pair(self, name: str, left: bool, right: bool) -> bool:
        """Record the truth of both sides of the pair ``name`` (``"P <=> Q"``); return whether they agree.

        A sampled check with pairs is CONFIRMED only when, for every pair, each side was seen
        true and seen false (otherwise it is VACUOUS for the missing side, see :meth:`uncovered`).
        """
        left, right = bool(left), bool(right)
        case = PAIR_CASES[0] if left and right else PAIR_CASES[1] if not (left or right) else \
            PAIR_CASES[2] if left else PAIR_CASES[3]
        row = self.pairs.setdefault(name, {c: 0 for c in PAIR_CASES})
        row[case] = row.get(case, 0) + 1
        return left == right

    def uncovered(self, required: Sequence[str] = ()) -> list[str]:
        """Every pair with a side never seen true or never seen false, and every ``required`` pair never tested."""
        out = [f"{name}: never tested" for name in required if name not in self.pairs]
        for name, row in self.pairs.items():
            seen = {"left true": row.get(PAIR_CASES[0], 0) + row.get(PAIR_CASES[2], 0),
                    "left false": row.get(PAIR_CASES[1], 0) + row.get(PAIR_CASES[3], 0),
                    "right true": row.get(PAIR_CASES[0], 0) + row.get(PAIR_CASES[3], 0),
                    "right false": row.get(PAIR_CASES[1], 0) + row.get(PAIR_CASES[2], 0)}
            missing = [f"the {side.split()[0]} side was never seen {side.split()[1]}" for side, n in seen.items() if not n]
            if missing:
                out.append(f"{name}: {', '.join(missing)}")
        return out


def _tally_before(counterexample: dict) -> dict[str, int]:
    """The stored tally counts before the instance was built (``"tally_before"``), checked."""
    stored = counterexample.get("tally_before", {})
    if not (isinstance(stored, dict) and all(isinstance(k, str) and isinstance(v, int) and not isinstance(v, bool)
                                             for k, v in stored.items())):
        raise ValueError("the counterexample's \"tally_before\" is not an object of counts")
    return dict(stored)


def sampled_check(
    sample: Callable[[np.random.Generator, Tally], dict | None],
    full_count: int,
    quick_count: int,
    method: str,
    label: str,
    describe: str,
    required_kinds: Sequence[str] = (),
    required_pairs: Sequence[str] = (),
) -> Callable[[CheckContext], CheckResult]:
    """Run ``sample`` on independent seeded instances.

    ``sample`` returns ``None`` when the instance agrees with the claim, or a
    counterexample dict.  It records in the tally what kind of instance it built; if a kind
    named in ``required_kinds`` never occurs, the check is VACUOUS for that part.  Pairs
    "P <=> Q" recorded with :meth:`Tally.pair` must each have had both sides seen true and
    seen false, and every name in ``required_pairs`` must have been recorded; otherwise the
    check is VACUOUS for the missing side.

    Instance ``index`` draws from ``np.random.default_rng([base, index])`` and sees
    ``tally.index == index``; a stored counterexample keeps ``"seed": [base, index]`` and the
    tally counts before it was built (``"tally_before"``), so its replay rebuilds the same
    instance even for a sampler that reads the running counts.
    """

    def run(context: CheckContext) -> CheckResult:
        count = quick_count if context.quick else full_count
        tally = Tally()
        base = context.derived_seed(label)
        scope = f"{count} seeded instances ({describe}), base seed {base}"
        for index in range(count):
            rng = np.random.default_rng([base, index])
            before = dict(tally.counts)
            tally.index = index
            counter = sample(rng, tally)
            if counter is not None:
                counter = dict(counter)
                counter.update({"seed": [base, index], "tally_before": before})
                what = counter.get("part", "the statement fails")
                evidence = {"counts": dict(tally.counts)}
                if tally.pairs:
                    evidence["pairs"] = {k: dict(v) for k, v in tally.pairs.items()}
                return CheckResult("refuted", scope, method, evidence, counter, index + 1,
                                   f"{what} (seeded instance {index})")
        missing = [k for k in required_kinds if tally.counts.get(k, 0) == 0]
        uncovered = tally.uncovered(required_pairs)
        evidence = {"counts": dict(tally.counts), "base_seed": base}
        if tally.pairs:
            evidence["pairs"] = {k: dict(v) for k, v in tally.pairs.items()}
        if missing or uncovered:
            reasons = ([f"no instance of kind {', '.join(missing)}"] if missing else []) + \
                      [f"pair {u}" for u in uncovered]
            return CheckResult("vacuous", scope, method, evidence, None, count, "; ".join(reasons))
        covered = f"; {len(tally.pairs)} pair(s), each side seen true and false" if tally.pairs else ""
        return CheckResult("confirmed", scope + "; counts " + ", ".join(f"{k}: {v}" for k, v in sorted(tally.counts.items()))
                           + covered, method, evidence, None, count)

    def replay(counterexample: dict) -> CheckResult:
        """Re-run the one seeded instance ``np.random.default_rng([base, index])`` with ``tally.index = index``."""
        if not isinstance(counterexample, dict):
            raise ValueError("a counterexample is a JSON object")
        seed = counterexample.get("seed")
        if not (isinstance(seed, list) and len(seed) == 2
                and all(isinstance(v, int) and not isinstance(v, bool) and 0 <= v < 2 ** 64 for v in seed)):
            raise ValueError("the counterexample has no valid \"seed\": need [base, index], two non-negative integers")
        base, index = seed
        tally = Tally(counts=_tally_before(counterexample), index=index)
        counter = sample(np.random.default_rng([base, index]), tally)
        scope = f"replay of seeded instance {index} ({describe}), base seed {base}"
        evidence = {"counts": dict(tally.counts), "base_seed": base}
        if counter is None:
            return CheckResult("confirmed", scope, method, evidence, None, 1)
        counter = dict(counter)
        counter.update({"seed": [base, index], "tally_before": _tally_before(counterexample)})
        what = counter.get("part", "the statement fails")
        return CheckResult("refuted", scope, method, evidence, counter, 1, f"{what} (seeded instance {index})")

    replay.kind = "sampled"
    run.replay = replay
    return run


def fraction_rows(array: np.ndarray) -> list:
    """Nested lists of exact strings for a 2-D array of exact numbers."""
    from dqverify.numeric.tiers import to_fraction

    return [[str(to_fraction(v)) for v in row] for row in array]


def as_fraction(value: Any) -> Fraction:
    from dqverify.numeric.tiers import to_fraction

    return to_fraction(value)
