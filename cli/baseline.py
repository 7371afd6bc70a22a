"""``dqverify check --baseline FILE``: compare this run's verdicts with a committed results file.

The theorem-check CI contract for other repositories: commit the results of a run
(``dqverify check --json results-baseline.json``) and let CI compare each new run with it.

- A claim in both the baseline and this run whose verdict changed fails (exit 1).
- A claim of the baseline that the registry no longer has (removed or renamed) is *missing*
  and fails too (exit 1): a CI run should notice a statement disappearing.
- A claim of the baseline that the registry has but this run did not select
  (``--paper``/``--claim``) is out of scope and ignored.
- A claim of this run that the baseline does not have is *new*: it is reported and does
  not fail (record it by refreshing the baseline).
- A baseline that cannot be read, is not ``dqverify.results/1`` or has no claims at all gives
  exit 2 (one line).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

from dqverify.proofs.model import Verdict
from dqverify.proofs.runner import RESULTS_SCHEMA

from .errors import UsageError
from .files import read_json

__all__ = ["Baseline", "Comparison", "load_baseline", "compare"]

_VERDICTS = {v.value for v in Verdict}


@dataclass(frozen=True)
class Baseline:
    path: Path
    verdicts: dict[str, str]
    seed: Any = None
    quick: Any = None


@dataclass
class Comparison:
    changed: list[tuple[str, str, str]] = field(default_factory=list)   # (claim, baseline, now)
    missing: list[tuple[str, str]] = field(default_factory=list)        # (claim, baseline verdict)
    new: list[tuple[str, str]] = field(default_factory=list)            # (claim, verdict now)
    unchanged: int = 0
    out_of_scope: int = 0

    @property
    def ok(self) -> bool:
        return not self.changed and not self.missing


def load_baseline(path: Path) -> Baseline:
    """Read and validate a baseline results file (any problem is a one-line UsageError)."""
    data = read_json(path, "baseline")
    if not isinstance(data, dict):
        raise UsageError(f"baseline {path} is not a results document (no JSON object)")
    if data.get("schema") != RESULTS_SCHEMA:
        raise UsageError(f"baseline {path} has schema {data.get('schema')!r}, expected {RESULTS_SCHEMA!r}")
    records = data.get("claims")
    if not isinstance(records, list):
        raise UsageError(f"baseline {path} has no list of claims")
    if not records:
        raise UsageError(f"baseline {path} has no claims: every comparison would pass vacuously")
    verdicts: dict[str, str] = {}
    for position, record in enumerate(records):
        if not isinstance(record, dict) or not isinstance(record.get("id"), str):
            raise UsageError(f"baseline {path}: claim record {position} has no string id")
        verdict = record.get("verdict")
        if verdict not in _VERDICTS:
            raise UsageError(f"baseline {path}: claim {record['id']!r} has no valid verdict ({verdict!r})")
        if record["id"] in verdicts:
            raise UsageError(f"baseline {path}: claim {record['id']!r} appears twice")
        verdicts[record["id"]] = verdict
    return Baseline(Path(path), verdicts, data.get("seed"), data.get("quick"))


def compare(baseline: Baseline, now: dict[str, str], known_ids: Iterable[str]) -> Comparison:
    """Compare ``now`` (claim id -> verdict of this run) with the baseline."""
    known = set(known_ids)
    result = Comparison()
    for claim_id, before in baseline.verdicts.items():
        if claim_id in now:
            if now[claim_id] != before:
                result.changed.append((claim_id, before, now[claim_id]))
            else:
                result.unchanged += 1
        elif claim_id in known:
            result.out_of_scope += 1
        else:
            result.missing.append((claim_id, before))
    result.new = [(claim_id, verdict) for claim_id, verdict in now.items() if claim_id not in baseline.verdicts]
    return result
