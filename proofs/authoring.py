"""The public claim-authoring API: everything a paper author needs, and nothing private (issue #16).

Import it as ``from dqverify import authoring`` (or use ``dqverify.authoring``).  The names in
``__all__`` are stable under semantic versioning; anything else in dqverify may change.

A paper is a module (or an object) with

* ``KEY``: the paper key, letters, digits, ``-`` and ``_`` (every claim id is ``KEY:label[/variant]``);
* ``TITLE``: the citation, shown in the report (optional);
* ``NUMBERED_STATEMENTS``: the labels of the paper's numbered statements (optional; each must
  have a claim);
* ``claims()``: the :class:`Claim` objects, built explicitly (no registration by side effect).

``dqverify check --papers-from claims.py`` checks such a file; an installed distribution names
the module in the entry-point group ``dqverify.papers`` instead.  :func:`check_paper` runs one
from Python, which is what a test of the paper's own repository does.

The parts, by what they are for:

================================  ==============================================================
claims                            :class:`Claim`, :class:`Verdict`, :class:`Mutant`, :class:`Source`,
                                  :data:`SEVERITIES`, :func:`with_provenance`, :class:`Paper`
checks                            :class:`Check`, :class:`CheckResult`, :class:`CheckContext`,
                                  :func:`exact_sampled`, :func:`symbolic_identity`,
                                  :func:`sampled_check`, :func:`symbolic_identity_check`,
                                  :class:`SymbolicCase`, :func:`size_grid`, :class:`Tally`,
                                  :func:`reduction_check`, :func:`grid_only`, :func:`fraction_rows`
printed numbers (certified LP)    :class:`LinearProblem`, :class:`FeasiblePoint`,
                                  :class:`FarkasCertificate`, :class:`UpperBound`,
                                  :func:`decide_feasibility`, :func:`certified_upper_bound`,
                                  :func:`certified_lower_bound`
finite models                     :class:`FiniteSDQO`, :func:`random_sdqo_model`
brute force (exact, RREF over Q)  :func:`linear_map_matrix`, :func:`brute_force_solutions`,
                                  :func:`is_consistent`, :func:`solution_set`,
                                  :func:`min_weighted_norm_solution`, :func:`axyb_ground_truth`,
                                  :func:`hermitian_ground_truth`
instances (seeded, exact)         :func:`random_q`, :func:`random_dq`, :func:`random_rational_q`,
                                  :func:`random_rational_dq`, :func:`low_rank_q`, :func:`low_rank_dq`,
                                  :func:`random_low_rank`, :func:`with_rank_q`,
                                  :func:`random_hermitian`, :func:`eta_hermitian`,
                                  :func:`eta_hermitian_low_rank`, :func:`directed`, :func:`failing`
predicates                        :func:`quaternion_rank`, :func:`quaternion_pinv`,
                                  :func:`penrose_residuals`, :func:`is_moore_penrose`,
                                  :func:`left_projector`, :func:`right_projector`,
                                  :func:`is_hermitian`, :func:`is_eta_hermitian`
matrices and tiers                :class:`QMatrix`, :class:`DQMatrix`, :class:`SymbolicQMatrix`,
                                  :class:`SymbolicDQMatrix`, :data:`EXACT`, :data:`FLOAT64`,
                                  :func:`mp_tier`, :func:`ball_tier`, :class:`Tier`,
                                  :func:`tier_by_name`, :func:`to_fraction`
running                           :func:`check_paper`, :class:`Registry`
================================  ==============================================================

What a paper may import from dqverify (``tests/test_provenance.py`` checks the built-in papers):
the names of this ``__all__``; the names of ``dqverify.__all__``; and, from the public algebra
packages ``dqverify.numeric`` and ``dqverify.symbolic`` and from ``dqverify.conventions``, a
module (no part of its name starting with ``_``) and the documented names of that module's
``__all__``.  Nothing else: the rest of ``dqverify.proofs`` (the registry, the runner, the
modules these names come from), ``dqverify.reports`` and ``dqverify.cli`` are private.  The
built-in papers live below the package face ``dqverify``, so they import this module by its
defining name, ``dqverify.proofs.authoring``; it is the same module as ``dqverify.authoring``.

A tiny paper, written and checked here (the doctest ``make test`` runs).  One claim is true and
one is false; the false one is REFUTED with a counterexample that replays from its seed:

>>> from dqverify import authoring as dq
>>> def transpose_rank(rng, tally):
...     A = dq.low_rank_q(rng, 3, 2, int(rng.integers(0, 3)))
...     tally.add(f"rank {dq.quaternion_rank(A)}")
...     if dq.quaternion_rank(A) != dq.quaternion_rank(A.H):
...         return {"A": A.to_rows()}
>>> def commute(rng, tally):
...     A, B = dq.random_q(rng, 2, 2), dq.random_q(rng, 2, 2)
...     tally.add("2 x 2")
...     if A @ B != B @ A:
...         return {"A": A.to_rows(), "B": B.to_rows()}
>>> class Tiny:
...     KEY, TITLE, NUMBERED_STATEMENTS = "tiny", "A tiny paper", ("lem1", "lem2")
...     @staticmethod
...     def claims():
...         return [
...             dq.Claim("tiny:lem1", "rank of the conjugate transpose", r"\\operatorname{rank} A^H = \\operatorname{rank} A",
...                      dq.Verdict.CONFIRMED, (dq.exact_sampled("ranks", "exact ranks", transpose_rank, 12, 6),),
...                      source=dq.Source(page=2, equation="(1.3)")),
...             dq.Claim("tiny:lem2", "quaternion matrices commute (false)", "AB = BA", dq.Verdict.REFUTED,
...                      (dq.exact_sampled("products", "2 x 2 products", commute, 12, 6),),
...                      severity="substantive"),
...         ]
>>> run = dq.check_paper(Tiny, quick=True)
>>> [(o.claim.id, o.verdict.value, o.as_expected) for o in run.outcomes]
[('tiny:lem1', 'CONFIRMED', True), ('tiny:lem2', 'REFUTED', True)]
>>> refuted = run.outcomes[1].checks[0]
>>> refuted[0].replay(refuted[1].counterexample).outcome        # the stored instance still fails
'refuted'
"""
from __future__ import annotations

from typing import Any, Callable, Sequence

import numpy as np

from dqverify.numeric import (
    EXACT,
    FLOAT64,
    DQMatrix,
    QMatrix,
    Tier,
    ball_tier,
    left_projector,
    mp_tier,
    penrose_residuals,
    quaternion_pinv,
    quaternion_rank,
    right_projector,
    tier_by_name,
    to_fraction,
)
from dqverify.symbolic import DualQuaternionMatrix as SymbolicDQMatrix
from dqverify.symbolic import QuaternionMatrix as SymbolicQMatrix

from .bruteforce import (
    SolutionSet,
    axyb_ground_truth,
    hermitian_ground_truth,
    min_weighted_norm_solution,
    random_hermitian,
    random_low_rank,
    solution_set,
)
from .checks import SymbolicCase, Tally, fraction_rows, sampled_check, size_grid, symbolic_identity_check
from .feasibility import FarkasCertificate, FeasiblePoint, LinearProblem, UpperBound
from .feasibility import decide as _decide
from .feasibility import lower_bound as _lower_bound
from .feasibility import upper_bound as _upper_bound
from .finite_models import FiniteSDQO
from .finite_models import random_model as _random_model
from .model import (
    METHODS,
    MUTATION_KINDS,
    OUTCOMES,
    SEVERITIES,
    Check,
    CheckContext,
    CheckResult,
    Claim,
    Mutant,
    Source,
    Verdict,
)
from .reduction_checks import grid_only, reduction_check

__all__ = [
    # claims
    "Claim", "Verdict", "Mutant", "MUTATION_KINDS", "Source", "SEVERITIES", "with_provenance", "Paper",
    # checks
    "Check", "CheckResult", "CheckContext", "OUTCOMES", "METHODS", "exact_sampled", "symbolic_identity",
    "sampled_check", "symbolic_identity_check", "SymbolicCase", "size_grid", "Tally",
    "reduction_check", "grid_only", "fraction_rows",
    # printed numbers: linear feasibility with exact certificates
    "LinearProblem", "FeasiblePoint", "FarkasCertificate", "UpperBound", "decide_feasibility",
    "certified_upper_bound", "certified_lower_bound",
    # finite models
    "FiniteSDQO", "random_sdqo_model",
    # brute force
    "linear_map_matrix", "brute_force_solutions", "is_consistent", "SolutionSet", "solution_set",
    "min_weighted_norm_solution", "axyb_ground_truth", "hermitian_ground_truth",
    # instances
    "random_q", "random_dq", "random_rational_q", "random_rational_dq", "low_rank_q", "low_rank_dq",
    "random_low_rank", "with_rank_q", "random_hermitian", "eta_hermitian", "eta_hermitian_low_rank",
    "directed", "failing",
    # predicates
    "quaternion_rank", "quaternion_pinv", "penrose_residuals", "is_moore_penrose", "left_projector",
    "right_projector", "is_hermitian", "is_eta_hermitian",
    # matrices and tiers
    "QMatrix", "DQMatrix", "SymbolicQMatrix", "SymbolicDQMatrix", "EXACT", "FLOAT64", "mp_tier", "ball_tier",
    "Tier", "tier_by_name", "to_fraction",
    # running
    "check_paper", "Registry",
]


def __getattr__(name: str):
    # Paper and Registry come from the registry, which imports the built-in papers, which import
    # this module: loaded on first use, so that either side may be imported first.
    if name in ("Paper", "Registry"):
        from . import registry

        return getattr(registry, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# --- provenance ---------------------------------------------------------------------------------

def with_provenance(claims: Sequence[Claim], sources: dict[str, Source],
                    severities: dict[str, tuple[str, str]] | None = None) -> list[Claim]:
    """``claims`` with ``source`` from ``sources`` and ``(severity, reason)`` from ``severities``, by claim id.

    Keeping a paper's provenance in two tables beside its claims keeps it reviewable in one place.
    Every claim must have a source, and every key of either table must name one of the claims
    (a typo in an id is an error, not a silently missing source).

    >>> c = Claim("tiny:lem2", "t", "AB = BA", Verdict.REFUTED)
    >>> [d] = with_provenance([c], {"tiny:lem2": Source(page=3, equation="(2.1)")},
    ...                       {"tiny:lem2": ("substantive", "false for 2 x 2 matrices")})
    >>> d.source.describe(), d.severity, d.severity_reason
    ('p. 3, eq. (2.1)', 'substantive', 'false for 2 x 2 matrices')
    """
    import dataclasses

    severities = severities or {}
    ids = [c.id for c in claims]
    stray = sorted((set(sources) | set(severities)) - set(ids))
    if stray:
        raise ValueError(f"provenance for claims that do not exist: {', '.join(stray)}")
    missing = [i for i in ids if i not in sources]
    if missing:
        raise ValueError(f"claims without a source: {', '.join(missing)}")
    out = []
    for claim in claims:
        severity, reason = severities.get(claim.id, (claim.severity, claim.severity_reason))
        out.append(dataclasses.replace(claim, source=sources[claim.id], severity=severity, severity_reason=reason))
    return out


# --- check builders ----------------------------------------------------------------------------

def exact_sampled(name: str, description: str, sample: Callable[[np.random.Generator, Tally], dict | None],
                  full: int = 40, quick: int = 10, *, label: str | None = None, describe: str = "",
                  required_kinds: Sequence[str] = (), required_pairs: Sequence[str] = (),
                  method: str = "exact", role: str = "decide") -> Check:
    """A :class:`Check` that runs ``sample`` on ``full`` (``quick`` with ``--quick``) seeded instances.

    ``sample(rng, tally)`` builds one instance from ``rng`` only, records its kind with
    ``tally.add(kind)`` (and both sides of an equivalence with ``tally.pair(name, left, right)``),
    and returns ``None`` when the statement holds on it, or a JSON-ready counterexample dict.
    ``label`` (default ``name``) seeds the instances: a mutant's check with the same label sees
    the same instances.  See :func:`sampled_check` for the scope, VACUOUS and the replay.
    """
    run = sampled_check(sample, full, quick, method, label or name, describe or description,
                        required_kinds=required_kinds, required_pairs=required_pairs)
    return Check(name, method, run, description, role)


def symbolic_identity(name: str, description: str, build: Callable[[tuple[int, ...]], SymbolicCase],
                      full_sizes: Sequence[tuple[int, ...]], quick_sizes: Sequence[tuple[int, ...]],
                      size_names: str, role: str = "decide") -> Check:
    """A :class:`Check` proving ``build(sizes).sides`` with generic real symbols at every size of a grid.

    ``build(sizes)`` returns a :class:`SymbolicCase`: the generic inputs by name (e.g.
    ``SymbolicQMatrix.generic("A", m, n)``) and the sides ``(label, lhs, rhs)`` that must agree.
    PROVED means: for exactly the sizes of the grid (the scope says which).
    """
    return Check(name, "symbolic", symbolic_identity_check(build, full_sizes, quick_sizes, size_names, name),
                 description, role)


# --- brute force --------------------------------------------------------------------------------

def _kind(kind: type | None, example: Any = None) -> type:
    if kind is not None:
        if kind not in (QMatrix, DQMatrix):
            raise ValueError("kind must be QMatrix or DQMatrix")
        return kind
    return type(example) if isinstance(example, (QMatrix, DQMatrix)) else QMatrix


def linear_map_matrix(fn: Callable[..., Any], shapes: Sequence[tuple[int, int]], kind: type = QMatrix) -> np.ndarray:
    """The exact real matrix of a linear map of quaternion (or DQ) matrices, column by column.

    ``fn(X1, X2, ...)`` takes unknowns of the given ``shapes`` (``kind`` matrices, exact tier) and
    returns one matrix.  Coordinates are the components of every entry, flattened as
    ``M.data.reshape(-1)`` (component, row, column), the unknowns one after another.  The matrix
    comes from the map itself, so it shares no formula with a closed form under test.

    >>> A = QMatrix.from_rows([[[0, 1, 0, 0]]])                 # i
    >>> M = linear_map_matrix(lambda X: A @ X, [(1, 1)])        # X -> i X
    >>> [[str(v) for v in row] for row in M]
    [['0', '-1', '0', '0'], ['1', '0', '0', '0'], ['0', '0', '0', '-1'], ['0', '0', '1', '0']]
    """
    kind = _kind(kind)
    sizes = [kind.NCOMP * m * n for m, n in shapes]
    columns = []
    for which, (m, n) in enumerate(shapes):
        for t in range(sizes[which]):
            unknowns = []
            for other, (mo, no) in enumerate(shapes):
                data = EXACT.zeros((kind.NCOMP, mo, no))
                if other == which:
                    data.reshape(-1)[t] = EXACT.scalar(1)
                unknowns.append(kind(data, EXACT))
            image = fn(*unknowns)
            columns.append(np.asarray(image.data).reshape(-1, 1))
    if not columns:
        raise ValueError("the map has no unknowns")
    return np.hstack(columns)


def brute_force_solutions(fn: Callable[..., Any], shapes: Sequence[tuple[int, int]], rhs: Any,
                          kind: type | None = None) -> tuple[SolutionSet, list | None]:
    """Solve ``fn(X1, ...) = rhs`` exactly by RREF over Q: the solution set and one solution (or ``None``).

    >>> A = QMatrix.from_rows([[[1, 0, 0, 0]], [[0, 0, 0, 0]]])           # A = [1; 0]
    >>> space, X = brute_force_solutions(lambda X: A @ X, [(1, 1)], QMatrix.from_rows([[[0, 1, 0, 0]], [[0, 0, 0, 0]]]))
    >>> space.consistent, X[0].to_rows()
    (True, [[['0', '1', '0', '0']]])
    >>> brute_force_solutions(lambda X: A @ X, [(1, 1)], QMatrix.from_rows([[[0, 0, 0, 0]], [[1, 0, 0, 0]]]))[0].consistent
    False
    """
    kind = _kind(kind, rhs)
    M = linear_map_matrix(fn, shapes, kind)
    c = EXACT.asarray(np.asarray(rhs.to_tier(EXACT).data).reshape(-1, 1))
    space = solution_set(M, c)
    if not space.consistent:
        return space, None
    out, start = [], 0
    for m, n in shapes:
        size = kind.NCOMP * m * n
        out.append(kind(space.particular[start:start + size, 0].reshape(kind.NCOMP, m, n), EXACT))
        start += size
    return space, out


def is_consistent(fn: Callable[..., Any], shapes: Sequence[tuple[int, int]], rhs: Any, kind: type | None = None) -> bool:
    """Whether ``fn(X1, ...) = rhs`` has a solution, decided exactly by brute force (:func:`brute_force_solutions`)."""
    return brute_force_solutions(fn, shapes, rhs, kind)[0].consistent


# --- instance generators --------------------------------------------------------------------------

def random_q(rng: np.random.Generator, m: int, n: int, bound: int = 2, tier: Tier = EXACT) -> QMatrix:
    """An ``m x n`` quaternion matrix with integer components in ``-bound..bound``."""
    return QMatrix.random_integer(m, n, rng, tier=tier, bound=bound)


def random_dq(rng: np.random.Generator, m: int, n: int, bound: int = 2, tier: Tier = EXACT) -> DQMatrix:
    """An ``m x n`` dual quaternion matrix with integer components in ``-bound..bound``."""
    return DQMatrix.random_integer(m, n, rng, tier=tier, bound=bound)


def _rational(rng: np.random.Generator, shape: tuple[int, ...], bound: int, denominator: int) -> np.ndarray:
    from fractions import Fraction

    numerators = rng.integers(-bound * denominator, bound * denominator + 1, size=shape)
    denominators = rng.integers(1, denominator + 1, size=shape)
    out = np.empty(shape, dtype=object)
    for index in np.ndindex(*shape):
        out[index] = Fraction(int(numerators[index]), int(denominators[index]))
    return EXACT.asarray(out)


def random_rational_q(rng: np.random.Generator, m: int, n: int, bound: int = 2, denominator: int = 4) -> QMatrix:
    """An exact quaternion matrix with rational components p/q, |p/q| <= bound, 1 <= q <= denominator.

    >>> A = random_rational_q(np.random.default_rng(1), 1, 1)
    >>> A.tier == EXACT, len(A.to_rows()[0][0])
    (True, 4)
    """
    return QMatrix(_rational(rng, (4, m, n), bound, denominator), EXACT)


def random_rational_dq(rng: np.random.Generator, m: int, n: int, bound: int = 2, denominator: int = 4) -> DQMatrix:
    """An exact dual quaternion matrix with rational components (see :func:`random_rational_q`)."""
    return DQMatrix(_rational(rng, (8, m, n), bound, denominator), EXACT)


def low_rank_q(rng: np.random.Generator, m: int, n: int, rank: int, bound: int = 2) -> QMatrix:
    """An integer quaternion matrix of rank at most ``rank`` (F G with F m x r, G r x n)."""
    if rank <= 0:
        return QMatrix.zeros(m, n)
    if rank >= min(m, n):
        return QMatrix.random_integer(m, n, rng, bound=bound)
    return QMatrix.random_integer(m, rank, rng, bound=bound) @ QMatrix.random_integer(rank, n, rng, bound=bound)


def low_rank_dq(rng: np.random.Generator, m: int, n: int, rank: int) -> DQMatrix:
    """A DQ matrix whose standard part has rank at most ``rank`` (where theorems break); random dual part."""
    return DQMatrix.from_parts(low_rank_q(rng, m, n, rank), QMatrix.random_integer(m, n, rng, bound=2))


def eta_hermitian_low_rank(rng: np.random.Generator, n: int, eta: str) -> DQMatrix:
    """``F F^{eta*}`` for a DQ matrix F of n x r: eta-Hermitian, standard part of rank <= r (r drawn in 0..n)."""
    r = int(rng.integers(0, n + 1))
    if r == 0:
        return DQMatrix.zeros(n, n)
    F = DQMatrix.random_integer(n, r, rng, bound=2)
    return F @ F.eta_conjugate(eta)


def eta_hermitian(rng: np.random.Generator, n: int, eta: str) -> DQMatrix:
    """A random eta-Hermitian DQ matrix (Z + Z^{eta*})."""
    Z = DQMatrix.random_integer(n, n, rng, bound=2)
    return Z + Z.eta_conjugate(eta)


def failing(conditions: dict[str, bool], names: dict[str, str]) -> list[str]:
    """The slugs of ``names`` (slug -> condition name) whose condition is false, in order.

    >>> failing({"(1) A = 0": True, "(2) B = 0": False}, {"a": "(1) A = 0", "b": "(2) B = 0"})
    ['b']
    """
    return [slug for slug, name in names.items() if not conditions[name]]


def directed(rng: np.random.Generator, build: Callable[[np.random.Generator], Any], accept: Callable[[Any], bool],
             tries: int) -> Any:
    """``build(rng)`` again until ``accept(instance)`` (at most ``tries`` draws; the last draw otherwise).

    With :func:`failing`, this makes an instance where exactly one condition of a theorem fails:
    ``directed(rng, build, lambda inst: failing(conditions(inst), NAMES) == ["c3lb3"], 64)``.
    The instance is a function of the generator's state alone, so it replays from its seed.
    """
    instance = build(rng)
    for _ in range(tries - 1):
        if accept(instance):
            return instance
        instance = build(rng)
    return instance


def with_rank_q(rng: np.random.Generator, m: int, n: int, rank: int, bound: int = 2, tries: int = 32) -> QMatrix:
    """An integer quaternion matrix of quaternion rank exactly ``rank`` (``F G``, redrawn until it is).

    >>> quaternion_rank(with_rank_q(np.random.default_rng(0), 3, 3, 2))
    2
    """
    if not 0 <= rank <= min(m, n):
        raise ValueError(f"a {m} x {n} matrix has rank 0..{min(m, n)}, not {rank}")
    for _ in range(tries):
        A = low_rank_q(rng, m, n, rank, bound)
        if quaternion_rank(A) == rank:
            return A
    raise ArithmeticError(f"no {m} x {n} matrix of rank {rank} in {tries} draws; raise bound")


# --- printed numbers: linear feasibility with exact certificates -----------------------------------

def decide_feasibility(problem: LinearProblem):
    """Whether ``{z : A z <= b, lower <= z <= upper}`` is empty, with a certificate checked over Q.

    The answer's ``status`` is ``feasible`` (a :class:`FeasiblePoint`), ``infeasible`` (a
    :class:`FarkasCertificate`) or ``undecided``; HiGHS only proposes, and a float error can make
    a question undecided, never wrongly decided.  This is how a printed example is held against its
    printed numbers: one rounding of the printed inputs must explain every printed output.

    >>> square = LinearProblem.from_rows([[1, 1]], [1], lower=[0, 0], upper=[1, 1])
    >>> decide_feasibility(square).status
    'feasible'
    """
    return _decide(problem)


def certified_upper_bound(problem: LinearProblem, c: Sequence[Any]):
    """A rigorous :class:`UpperBound` on ``max c^T z`` over the problem's polyhedron (weak duality, exact)."""
    return _upper_bound(problem, c)


def certified_lower_bound(problem: LinearProblem, c: Sequence[Any]):
    """``(value, certificate)``: a rigorous lower bound on ``min c^T z`` over the polyhedron, or ``None``."""
    return _lower_bound(problem, c)


def random_sdqo_model(rng: np.random.Generator, size: int = 3, dual_size: int = 3,
                      equality_only: bool = False) -> FiniteSDQO:
    """A random finite model of a standard dual quaternion optimization problem (:class:`FiniteSDQO`).

    ``size`` standard parts and ``dual_size`` dual parts; the standard part of every function
    depends on the standard part of the variable only, and dual numbers compare in the total
    (lexicographic) order.  ``equality_only`` leaves out the inequality constraints.
    """
    return _random_model(rng, size, dual_size, equality_only)


# --- predicates -------------------------------------------------------------------------------------

def _close(M: Any, N: Any, tol: float) -> bool:
    if M.shape != N.shape:
        return False
    if M.tier.is_exact:
        return M == N
    return M.max_abs_difference(N) <= tol


def is_hermitian(M: Any, tol: float = 0.0) -> bool:
    """``M^H = M`` (exactly in the exact tier; within ``tol`` in the largest entry otherwise).

    >>> is_hermitian(QMatrix.from_rows([[[1, 0, 0, 0], [0, 1, 0, 0]], [[0, -1, 0, 0], [2, 0, 0, 0]]]))
    True
    """
    return _close(M.H, M, tol)


def is_eta_hermitian(M: Any, eta: str, tol: float = 0.0) -> bool:
    """``M^{eta*} = M`` with ``A^{eta*} = -eta A^H eta``, eta in i, j, k (paper dqsys, Definition 2.2)."""
    return _close(M.eta_conjugate(eta), M, tol)


def is_moore_penrose(A: QMatrix, X: QMatrix, tol: float = 0.0) -> bool:
    """Whether ``X`` satisfies the four Penrose equations for ``A`` (largest residual at most ``tol``).

    >>> A = with_rank_q(np.random.default_rng(3), 3, 2, 1)
    >>> is_moore_penrose(A, quaternion_pinv(A)), is_moore_penrose(A, A.H)
    (True, False)
    """
    return max(penrose_residuals(A, X)) <= tol


# --- running ----------------------------------------------------------------------------------------

def check_paper(paper: Any, claims: Sequence[str] = (), *, quick: bool = False, seed: int = 0,
                timeout: float | None = None, jobs: int = 1):
    """Validate a paper (module, object or :class:`Paper`) as ``--papers-from`` does, and check its claims.

    Returns the :class:`~dqverify.proofs.runner.RunResult` (``.outcomes``, ``.unexpected()``) of
    the claims named, or of every claim of the paper.  A broken paper raises
    :class:`~dqverify.proofs.registry.PluginError` with the one line the command line prints.
    """
    from .registry import PAPERS, Registry, _papers_of, validate_paper
    from .runner import check

    papers = _papers_of(paper, f"object {getattr(paper, '__name__', type(paper).__name__)}")
    taken = {f"paper:{key}": f"the built-in paper {key}" for key in PAPERS}
    found: list[Claim] = []
    for one in papers:
        found += validate_paper(one, taken)
        taken[f"paper:{one.key}"] = one.source
    ids = {c.id for c in found}
    if any(ref not in ids for c in found for ref in (*c.uses, *c.parts)):
        from .registry import default_registry

        found = [*default_registry().claims, *found]
    registry = Registry(tuple(found), tuple(papers))
    chosen = list(claims) or sorted(ids, key=[c.id for c in found].index)
    return check(chosen, quick=quick, seed=seed, timeout=timeout, jobs=jobs, registry=registry)
