"""``dqverify check --claim ID --replay FILE``: re-run one stored counterexample.

FILE is a results document (``dqverify.results/1``) from an earlier run, the record of one
claim from such a document, or a bare counterexample object.  The counterexample is handed
to the replay of the check that stored it (``Check.replay``): a sampled check re-runs its one
seeded instance, a symbolic identity check rebuilds the case at the stored sizes and
re-evaluates it at the stored integer inputs.  Other checks are deterministic, so they are
re-run whole, with the seed and scope (``--quick``) of the results file.

Exit codes (documented in ``dqverify check --help``):

- 0: the stored counterexample reproduces: the check still fails on it;
- 1: it no longer fails (the claim now holds on that instance);
- 2: the file cannot be read, does not hold a counterexample of that claim, or the
  counterexample does not fit the check (one line on stderr).
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any, TextIO

from dqverify.errors import InputError

from .model import Check, CheckContext, CheckResult, Claim, jsonable
from .runner import RESULTS_SCHEMA, _run_check

__all__ = ["locate", "replay_claim"]

EXIT_REPRODUCES, EXIT_NO_LONGER_FAILS = 0, 1
_SHOW = 3000                  # characters of a counterexample printed


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def locate(data: Any, claim: Claim, path: Path) -> tuple[dict, str | None, dict]:
    """Find the stored counterexample of ``claim`` in ``data``.

    Returns ``(counterexample, check_name or None, run settings)``; the run settings are
    ``{"seed": ..., "quick": ...}`` when the file is a whole results document.
    """
    if not isinstance(data, dict):
        raise InputError(f"{path} holds no JSON object (a results file, a claim record or a counterexample)")
    settings: dict = {}
    record: dict | None = None
    if "schema" in data or "claims" in data:
        if data.get("schema") != RESULTS_SCHEMA:
            raise InputError(f"{path} has schema {data.get('schema')!r}, expected {RESULTS_SCHEMA!r}")
        records = data.get("claims")
        if not isinstance(records, list):
            raise InputError(f"{path} has no list of claims")
        found = [r for r in records if isinstance(r, dict) and r.get("id") == claim.id]
        if not found:
            raise InputError(f"{path} has no record of claim {claim.id}")
        record = found[0]
        if _is_int(data.get("seed")):
            settings["seed"] = data["seed"]
        if isinstance(data.get("quick"), bool):
            settings["quick"] = data["quick"]
    elif "id" in data and any(key in data for key in ("verdict", "evidence", "counterexample")):
        if data["id"] != claim.id:
            raise InputError(f"{path} holds the record of claim {data['id']!r}, not {claim.id}")
        record = data
    if record is None:                      # a bare counterexample
        name = data.get("check") if isinstance(data.get("check"), str) else None
        return data, name, settings
    counterexample = record.get("counterexample")
    if not counterexample:
        verdict = record.get("verdict", "unknown")
        if claim.parts:
            raise InputError(f"claim {claim.id} has no stored counterexample (verdict {verdict}); it is made of parts "
                             f"({', '.join(claim.parts)}): replay a refuted part")
        raise InputError(f"claim {claim.id} has no stored counterexample (verdict {verdict}); "
                         f"only a REFUTED claim can be replayed")
    if not isinstance(counterexample, dict):
        raise InputError(f"the stored counterexample of {claim.id} in {path} is not a JSON object")
    name = record.get("counterexample_check")
    if not isinstance(name, str):             # results written before the record named its check
        evidence = record.get("evidence")
        name = None
        if isinstance(evidence, list):
            name = next((e.get("name") for e in evidence
                         if isinstance(e, dict) and e.get("counterexample") and isinstance(e.get("name"), str)), None)
    return counterexample, name, settings


def _kind_of(counterexample: dict) -> str | None:
    seed = counterexample.get("seed")
    if isinstance(seed, list) and len(seed) == 2 and all(_is_int(v) for v in seed):
        return "sampled"
    if "sizes" in counterexample and "identity" in counterexample:
        return "symbolic"
    return None


def _choose_check(claim: Claim, name: str | None, counterexample: dict) -> Check:
    if name is not None:
        for check in claim.checks:
            if check.name == name:
                return check
        raise InputError(f"claim {claim.id} has no check named {name!r} (was the registry changed since?)")
    if len(claim.checks) == 1:
        return claim.checks[0]
    kind = _kind_of(counterexample)
    fitting = [c for c in claim.checks if kind and getattr(c.replay, "kind", None) == kind]
    if len(fitting) == 1:
        return fitting[0]
    raise InputError(f"the counterexample does not say which check of {claim.id} stored it; "
                     f"pass the claim's record or the whole results file (or add \"check\": NAME)")


def _show(value: Any) -> str:
    text = json.dumps(jsonable(value), sort_keys=True)
    return text if len(text) <= _SHOW else text[:_SHOW] + f" ... ({len(text)} characters)"


def replay_claim(claim: Claim, data: Any, path: Path, seed: int, quick: bool, out: TextIO) -> int:
    """Replay the stored counterexample of ``claim`` in ``data`` (the parsed JSON of ``path``); print what happened.

    Raises :class:`dqverify.errors.InputError` when ``data`` holds no usable counterexample of the claim.
    """
    if not claim.checks:
        if claim.parts:
            raise InputError(f"claim {claim.id} is made of parts ({', '.join(claim.parts)}): replay a refuted part")
        raise InputError(f"claim {claim.id} has no check to replay")
    counterexample, name, settings = locate(data, claim, path)
    check = _choose_check(claim, name, counterexample)
    print(f"replay of {claim.id}, check {check.name!r} ({check.method})", file=out)
    print(f"stored counterexample: {_show(counterexample)}", file=out)
    if check.replay is not None:
        try:
            result: CheckResult = check.replay(counterexample)
        except ValueError as error:
            raise InputError(f"cannot replay the counterexample of {claim.id}: {str(error).splitlines()[0]}") from None
        except Exception as error:   # a counterexample that does not fit the check's inputs
            detail = str(error).splitlines()[0] if str(error) else ""
            raise InputError(f"cannot replay the counterexample of {claim.id}: {type(error).__name__}"
                             f"{': ' + detail if detail else ''}") from None
        how = "the stored instance alone"
    else:
        context = CheckContext(seed=settings.get("seed", seed), quick=settings.get("quick", quick))
        result = _run_check(check, context)
        how = f"the whole check again (seed {context.seed}{', quick' if context.quick else ''})"
    print(f"replayed {how}: {result.scope}", file=out)
    if result.outcome == "refuted":
        now, stored = jsonable(result.counterexample), jsonable(counterexample)
        same = isinstance(now, dict) and all(stored.get(key) == value for key, value in now.items())
        print(f"REPRODUCED: the check still fails: {result.reason}", file=out)
        if same:
            print("the instance found agrees with the stored counterexample", file=out)
        else:
            print(f"counterexample now: {_show(result.counterexample)}", file=out)
        return EXIT_REPRODUCES
    print(f"NOT REPRODUCED: the check now gives {result.outcome}"
          f"{': ' + result.reason if result.reason else ''}", file=out)
    return EXIT_NO_LONGER_FAILS
