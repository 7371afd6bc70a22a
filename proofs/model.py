"""The claim model: claims, checks, check results and how verdicts are computed.

A verdict is never typed in.  Each check returns a :class:`CheckResult` with an outcome;
:func:`combine` turns the outcomes of a claim's checks (or the verdicts of its parts)
into the claim's verdict.  Only the *expected* verdict, the theorem-check CI contract,
is recorded by hand.

Combination rules (in this order):

1. no checks and no parts: NOT_CHECKED;
2. any deciding or corroborating check found a counterexample: REFUTED;
3. any check ran out of time or precision: INCONCLUSIVE;
4. every deciding check met no instance satisfying the hypotheses: VACUOUS;
   some but not all did: INCONCLUSIVE (part of the statement was never exercised);
5. a float64 check never confirms alone: if every passing deciding check is float64,
   INCONCLUSIVE (numerical honesty);
6. every deciding check proved its statement over its scope: PROVED;
7. otherwise CONFIRMED.

>>> combine([CheckResult("proved", "m,n <= 3", "symbolic")]).verdict
<Verdict.PROVED: 'PROVED'>
>>> combine([CheckResult("confirmed", "20 samples", "float64")]).verdict
<Verdict.INCONCLUSIVE: 'INCONCLUSIVE'>
"""
from __future__ import annotations

import enum
import hashlib
import re
from dataclasses import dataclass, field
from typing import Any, Callable, Sequence

import numpy as np
from dqverify.schemas import VERDICTS

__all__ = [
    "Verdict",
    "Mutant",
    "MUTATION_KINDS",
    "MUTANT_SEPARATOR",
    "OUTCOMES",
    "METHODS",
    "CheckResult",
    "Check",
    "Claim",
    "Source",
    "SEVERITIES",
    "check_origin",
    "CheckContext",
    "Decision",
    "combine",
    "combine_parts",
]


class Verdict(str, enum.Enum):
    """The verdicts of :data:`dqverify.schemas.VERDICTS`, in that order."""
    PROVED = "PROVED"
    CONFIRMED = "CONFIRMED"
    REFUTED = "REFUTED"
    INCONCLUSIVE = "INCONCLUSIVE"
    VACUOUS = "VACUOUS"
    NOT_CHECKED = "NOT_CHECKED"


assert tuple(v.value for v in Verdict) == VERDICTS, "Verdict must follow dqverify.schemas.VERDICTS"


OUTCOMES = ("proved", "confirmed", "refuted", "inconclusive", "vacuous")
METHODS = ("symbolic", "exact", "ball", "mp", "float64")


@dataclass(frozen=True)
class CheckResult:
    """What one check found.

    ``outcome`` is one of :data:`OUTCOMES`; ``scope`` says exactly what was covered
    (sizes, sample counts, seeds, tiers); ``evidence`` is JSON-serializable detail;
    ``counterexample`` is a replayable instance when the outcome is ``refuted``.
    """

    outcome: str
    scope: str
    method: str
    evidence: dict = field(default_factory=dict)
    counterexample: dict | None = None
    instances: int = 0
    reason: str = ""

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise ValueError(f"unknown outcome {self.outcome!r}")
        if self.method not in METHODS:
            raise ValueError(f"unknown method {self.method!r}")
        if self.outcome == "refuted" and not self.counterexample:
            raise ValueError("a refuted check must carry its counterexample")


@dataclass(frozen=True)
class CheckContext:
    """Run settings handed to every check.  Randomness comes only from :meth:`rng`."""

    seed: int = 0
    quick: bool = False

    def derived_seed(self, *labels: str) -> int:
        """A seed derived from the run seed and the labels (stable across runs and machines)."""
        text = "\x1f".join([str(self.seed), *labels]).encode()
        return int.from_bytes(hashlib.sha256(text).digest()[:8], "big")

    def rng(self, *labels: str) -> np.random.Generator:
        """A private generator; the global random state is never used."""
        return np.random.default_rng(self.derived_seed(*labels))


@dataclass(frozen=True)
class Check:
    """A named procedure that decides (``role='decide'``) or corroborates a claim.

    A corroborating check can refute a claim or make it inconclusive, but it does not
    weaken a proof: it extends evidence (for example, exact samples beyond the sizes
    a symbolic proof covered).

    ``replay`` re-runs one stored counterexample: it takes the counterexample dict (as
    stored in the results JSON) and returns a :class:`CheckResult`, ``refuted`` when the
    instance still fails.  When it is not given, it is taken from ``run.replay`` if the
    run function carries one (:func:`proofs.checks.sampled_check` and
    :func:`proofs.checks.symbolic_identity_check` do); otherwise it stays ``None`` and a
    replay re-runs the whole check, which is deterministic for a given seed.
    """

    name: str
    method: str
    run: Callable[[CheckContext], CheckResult]
    description: str = ""
    role: str = "decide"
    replay: Callable[[dict], CheckResult] | None = None

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"unknown method {self.method!r}")
        if self.role not in ("decide", "corroborate"):
            raise ValueError(f"unknown role {self.role!r}")
        if self.replay is None and callable(getattr(self.run, "replay", None)):
            object.__setattr__(self, "replay", self.run.replay)


#: What a mutant changed in the statement it was made from (issue #13).
MUTATION_KINDS = ("drop-condition", "flip-sign", "conjugation", "transpose", "move-number", "swap-size", "other")
_SLUG = re.compile(r"^[a-z0-9][a-z0-9.+=_-]*$")


@dataclass(frozen=True)
class Mutant:
    """A statement made false on purpose by changing one thing in a claim.

    ``dqverify check --mutants`` runs ``checks`` as a claim of its own, expecting REFUTED: a
    mutant that survives shows a check without the power to reject that change (a gap in an
    instance generator), or a redundant condition (then a claim of its own, to be proved).
    ``name`` is a slug, unique within the claim (``drop-c3lb3``, ``entry-x11-st.1+0.05``).
    """

    name: str
    kind: str
    description: str
    checks: tuple[Check, ...]

    def __post_init__(self) -> None:
        if not _SLUG.match(self.name):
            raise ValueError(f"mutant name {self.name!r} is not a slug (lower case, digits, . + = _ -)")
        if self.kind not in MUTATION_KINDS:
            raise ValueError(f"unknown mutation kind {self.kind!r}; one of {', '.join(MUTATION_KINDS)}")
        if not self.checks:
            raise ValueError(f"mutant {self.name!r} has no check")


MUTANT_SEPARATOR = "~"

#: How much a REFUTED claim's error matters (issue #16): ``substantive``, the theorem as stated is
#: false; ``presentational``, a typo, a wrong size or an OCR reading, where the corrected form holds
#: and the conclusion survives.
SEVERITIES = ("substantive", "presentational")


@dataclass(frozen=True)
class Source:
    """Where a statement is printed: page, equation, and the line span in the paper's text file.

    * ``file``: the paper's text file the line span refers to (for the built-in papers, the OCR'd
      text in ``shared/papers/``, e.g. ``000_012be04306e63811.txt``);
    * ``lines``: ``(first, last)``, 1-based and inclusive, the lines of ``file`` where the statement
      is printed (a corrected claim points at the printed statement it corrects);
    * ``equation``: the paper's own label, e.g. ``"Theorem 3.5, (5)-(7)"`` or ``"(9)"``;
    * ``quote``: a short verbatim phrase (at most 80 characters) from the span, so that a lint can
      tell the span still says what the claim is about, even if the text file is re-OCR'd;
    * ``page``: the printed page, when the text marks it.  The OCR texts of the three built-in
      papers carry no page markers (the only printed page number they kept is dqsys's "12", at
      line 462), so their ``page`` is an *estimate* from the position of the span's first line:
      ``1 + c // 2540``, with ``c`` the number of characters before that line and 2540 characters
      a page (calibrated on that "12": 30490 characters precede it).  It may be a page or two off
      for axyb and sdqo, whose layouts differ; the line span and the quote are exact.
      ``tests/test_provenance.py`` recomputes every estimate from the text.

    >>> Source(page=7, equation="(3.2)", lines=(120, 131)).describe()
    'p. 7, eq. (3.2), lines 120-131'
    """

    page: int | str | None = None
    equation: str = ""
    lines: tuple[int, int] | None = None
    file: str = ""
    quote: str = ""

    def __post_init__(self) -> None:
        if self.lines is not None:
            lines = tuple(self.lines)
            if len(lines) != 2 or not all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in lines) \
                    or lines[0] > lines[1]:
                raise ValueError(f"lines must be (first, last), positive and in order; got {self.lines!r}")
            object.__setattr__(self, "lines", lines)
        if len(self.quote) > 80 or "\n" in self.quote:
            raise ValueError(f"a quote is one line of at most 80 characters; got {len(self.quote)}: {self.quote[:40]!r}...")

    def describe(self) -> str:
        parts = []
        if self.file:
            parts.append(self.file)
        if self.page not in (None, ""):
            parts.append(f"p. {self.page}")
        if self.equation:          # "(3.2)" is an equation; "Theorem 3.5, (5)-(7)" names itself
            parts.append(f"eq. {self.equation}" if self.equation.startswith("(") else self.equation)
        if self.lines is not None:
            parts.append(f"lines {self.lines[0]}-{self.lines[1]}" if self.lines[0] != self.lines[1]
                         else f"line {self.lines[0]}")
        return ", ".join(parts)

    def as_json(self) -> dict:
        return {"page": self.page, "equation": self.equation,
                "lines": list(self.lines) if self.lines is not None else None, "file": self.file,
                "quote": self.quote}


_MACHINERY = ("dqverify.proofs.checks", "dqverify.proofs.reduction_checks", "functools")


def check_origin(check: "Check") -> dict:
    """The ``module:function`` (and file, line) of the code a check runs, derived from ``check.run``.

    The builders (:func:`dqverify.proofs.checks.sampled_check`, ``symbolic_identity_check``,
    ``reduction_check``) return closures of their own; the origin is then the function they wrap
    (the sampler or the case builder), found in the closure.

    >>> def run(context):
    ...     return CheckResult("proved", "everything", "exact")
    >>> check_origin(Check("c", "exact", run))["function"].endswith(":run")
    True
    """
    import functools
    import inspect

    def unwrap(obj):
        while isinstance(obj, functools.partial):
            obj = obj.func
        return inspect.unwrap(obj) if callable(obj) else obj

    target = unwrap(check.run)
    seen = set()
    while getattr(target, "__module__", None) in _MACHINERY and id(target) not in seen:
        seen.add(id(target))
        cells = [unwrap(c.cell_contents) for c in (getattr(target, "__closure__", None) or ())
                 if _cell_full(c)]
        inner = [c for c in cells if inspect.isfunction(c)]
        if not inner:
            break
        outside = [c for c in inner if c.__module__ not in _MACHINERY]
        target = outside[0] if outside else inner[0]
    module = getattr(target, "__module__", None) or "?"
    name = getattr(target, "__qualname__", None) or type(target).__qualname__
    code = getattr(target, "__code__", None)
    return {"function": f"{module}:{name}", "file": code.co_filename if code else None,
            "line": code.co_firstlineno if code else None}


def _cell_full(cell) -> bool:
    try:
        cell.cell_contents
    except ValueError:
        return False
    return True


@dataclass(frozen=True)
class Claim:
    """One statement of a paper, as printed or corrected.

    ``id`` is ``<paper>:<label>[/<variant>]``.  ``reading`` records how the OCR'd text was
    read where it is garbled.  ``parts`` names sub-claims whose verdicts make this one's.
    """

    id: str
    title: str
    statement: str
    expected: Verdict
    checks: tuple[Check, ...] = ()
    uses: tuple[str, ...] = ()
    parts: tuple[str, ...] = ()
    form: str = "printed"
    reading: str = ""
    hypotheses: tuple[str, ...] = ()
    pending: str = ""
    mutants: tuple[Mutant, ...] = ()
    mutant_of: str = ""
    #: where the statement is printed (page, equation, line span); see :class:`Source`
    source: Source | None = None
    #: for a REFUTED claim: "substantive" or "presentational" (:data:`SEVERITIES`); "" when not given
    severity: str = ""
    #: one line: why that severity (what the counterexample shows, and whether the corrected form
    #: and the paper's conclusion survive)
    severity_reason: str = ""

    def __post_init__(self) -> None:
        if self.severity and self.severity not in SEVERITIES:
            raise ValueError(f"{self.id}: severity must be one of {', '.join(SEVERITIES)}, not {self.severity!r}")
        if self.severity_reason and not self.severity:
            raise ValueError(f"{self.id}: a severity_reason needs a severity")
        if "\n" in self.severity_reason:
            raise ValueError(f"{self.id}: severity_reason is one line")
        if self.source is not None and not isinstance(self.source, Source):
            raise ValueError(f"{self.id}: source must be a Source")

    def mutant_claims(self) -> list["Claim"]:
        """Each mutant as a claim ``<id>~<mutant name>`` whose expected verdict is REFUTED."""
        return [Claim(id=f"{self.id}{MUTANT_SEPARATOR}{m.name}", title=f"mutant of {self.id}: {m.description}",
                      statement=f"{self.statement} \\quad\\text{{[mutant: {m.description}]}}",
                      expected=Verdict.REFUTED, checks=m.checks, form=f"mutant ({m.kind})",
                      reading=m.description, mutant_of=self.id)
                for m in self.mutants]

    @property
    def paper(self) -> str:
        return self.id.split(":", 1)[0]

    @property
    def label(self) -> str:
        return self.id.split(":", 1)[1].split("/", 1)[0]

    @property
    def variant(self) -> str:
        rest = self.id.split(":", 1)[1]
        return rest.split("/", 1)[1] if "/" in rest else ""


@dataclass(frozen=True)
class Decision:
    verdict: Verdict
    scope: str
    reason: str = ""


def combine(results: Sequence[CheckResult], roles: Sequence[str] | None = None) -> Decision:
    """Compute a verdict from check results (rules in the module docstring)."""
    if not results:
        return Decision(Verdict.NOT_CHECKED, "no check yet", "no check is registered")
    roles = list(roles) if roles is not None else ["decide"] * len(results)
    deciding = [r for r, role in zip(results, roles) if role == "decide"]
    scope = "; ".join(f"[{r.method}] {r.scope}" for r in results)
    refuted = [r for r in results if r.outcome == "refuted"]
    if refuted:
        return Decision(Verdict.REFUTED, scope, refuted[0].reason or "a counterexample was found")
    stuck = [r for r in results if r.outcome == "inconclusive"]
    if stuck:
        return Decision(Verdict.INCONCLUSIVE, scope, stuck[0].reason or "a check could not decide")
    if not deciding:
        return Decision(Verdict.INCONCLUSIVE, scope, "only corroborating checks ran")
    vacuous = [r for r in deciding if r.outcome == "vacuous"]
    if len(vacuous) == len(deciding):
        return Decision(Verdict.VACUOUS, scope, "no instance met the hypotheses")
    if vacuous:
        return Decision(Verdict.INCONCLUSIVE, scope, "some deciding checks met no instance of their hypotheses")
    if all(r.method == "float64" for r in deciding):
        return Decision(Verdict.INCONCLUSIVE, scope, "float64 alone never confirms; no higher tier agreed")
    if all(r.outcome == "proved" for r in deciding):
        return Decision(Verdict.PROVED, scope)
    return Decision(Verdict.CONFIRMED, scope)


_ORDER = [Verdict.REFUTED, Verdict.INCONCLUSIVE, Verdict.NOT_CHECKED, Verdict.VACUOUS, Verdict.CONFIRMED, Verdict.PROVED]


def combine_parts(part_verdicts: dict[str, Verdict]) -> Decision:
    """Verdict of a claim made of parts: the weakest part decides.

    >>> combine_parts({"a": Verdict.PROVED, "b": Verdict.CONFIRMED}).verdict
    <Verdict.CONFIRMED: 'CONFIRMED'>
    """
    if not part_verdicts:
        return Decision(Verdict.NOT_CHECKED, "no parts")
    weakest = min(part_verdicts.values(), key=_ORDER.index)
    scope = "the conjunction of its parts: " + ", ".join(f"{k} {v.value}" for k, v in part_verdicts.items())
    reason = ""
    if weakest is not Verdict.PROVED:
        reason = "weakest part: " + ", ".join(k for k, v in part_verdicts.items() if v is weakest)
    return Decision(weakest, scope, reason)


def jsonable(value: Any) -> Any:
    """Convert evidence values to plain JSON (Fractions become strings)."""
    from fractions import Fraction

    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, Fraction):
        return str(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, enum.Enum):
        return value.value
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return str(value)
