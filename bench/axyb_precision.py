"""High-precision targets of issue #15: mixed-precision refinement of AX - YB = C (numeric/refine.py).

Targets (2 cores; FAIL printed when missed, never adjusted to what was measured):
* 50 correct digits, general and Hermitian: n = 16 <= 10 s, n = 64 <= 60 s.  "Correct" is checked
  against the exact solution at n <= 8 and against a 100-digit refinement above (its own run).
* certified ball enclosure (general problem) of radius <= 1e-40 at n = 32 <= 60 s.
Inputs: standard normal float64 data, ``numpy.random.default_rng(seed + n)``, seed 15 (printed).

    .venv/bin/python bench/axyb_precision.py            # every target
    .venv/bin/python bench/axyb_precision.py --quick    # n = 4 and 8 only (smoke test)
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dqverify.numeric import FLOAT64, DQMatrix  # noqa: E402
from dqverify.numeric.agreement import agreement_digits  # noqa: E402
from dqverify.numeric.refine import refine_axyb  # noqa: E402

SEED = 15
DIGITS_TARGETS = {16: 10.0, 64: 60.0}         # n -> seconds, 50 correct digits
ENCLOSURE_N, ENCLOSURE_SECONDS, ENCLOSURE_RADIUS = 32, 60.0, 1e-40
EXACT_MAX_N = 8


def problem(n: int):
    rng = np.random.default_rng(SEED + n)
    return tuple(DQMatrix(rng.standard_normal((8, n, n)), FLOAT64) for _ in range(3))


def correct_digits(result, A, B, C, hermitian):
    n = A.shape[0]
    if n <= EXACT_MAX_N:
        from dqverify.numeric.axyb import solve_axyb, solve_axyb_hermitian
        from dqverify.numeric.tiers import EXACT

        Ae, Be, Ce = (M.to_tier(EXACT) for M in (A, B, C))
        ref = (solve_axyb_hermitian if hermitian else solve_axyb)(Ae, Be, Ce)
        basis = "exact"
    else:
        ref = refine_axyb(A, B, C, hermitian=hermitian, digits=100)
        if not ref.converged:
            return None, f"100-digit reference did not converge: {ref.reason}"
        ref, basis = type("R", (), {"X": ref.X_exact, "Y": ref.Y_exact})(), "100-digit refinement"
    got = min(agreement_digits(result.X_exact, ref.X), agreement_digits(result.Y_exact, ref.Y))
    return got, basis


def run(n: int, hermitian: bool, enclose: bool = False):
    A, B, C = problem(n)
    t = time.perf_counter()
    try:
        result = refine_axyb(A, B, C, hermitian=hermitian, digits=50, enclose=enclose)
    except Exception as exc:               # a failed measurement is a FAIL, with the reason
        return {"n": n, "hermitian": hermitian, "error": f"{type(exc).__name__}: {exc}"}
    seconds = time.perf_counter() - t
    row = {"n": n, "hermitian": hermitian, "seconds": seconds, "converged": result.converged,
           "reason": result.reason, "steps": result.iterations, "inner": sum(result.inner_iterations),
           "digits_estimate": result.digits_estimate}
    if enclose:
        row["radius"] = result.enclosure.radius if result.enclosure else None
        row["enclosure_reason"] = result.enclosure_reason
    else:
        row["correct_digits"], row["checked_against"] = correct_digits(result, A, B, C, hermitian)
    return row


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", default=str(ROOT / "bench" / "precision-results.json"))
    args = parser.parse_args(argv)
    sizes = [4, 8] if args.quick else [8, 16, 64]
    rows, verdicts = [], []
    print(f"seed {SEED}", file=sys.stderr)
    for hermitian in (False, True):
        for n in sizes:
            print(f"refine {'hermitian' if hermitian else 'general'} n={n} ...", file=sys.stderr, flush=True)
            row = run(n, hermitian)
            rows.append(row)
            print(json.dumps(row, default=str))
            if n in DIGITS_TARGETS:
                ok = ("error" not in row and row["converged"] and (row["correct_digits"] or 0) >= 50
                      and row["seconds"] <= DIGITS_TARGETS[n])
                verdicts.append((f"50 digits {'hermitian' if hermitian else 'general'} n={n} <= "
                                 f"{DIGITS_TARGETS[n]:g} s", ok, row))
    if not args.quick:
        print(f"enclosure n={ENCLOSURE_N} ...", file=sys.stderr, flush=True)
        row = run(ENCLOSURE_N, False, enclose=True)
        rows.append(row)
        print(json.dumps(row, default=str))
        ok = ("error" not in row and row.get("radius") is not None and row["radius"] <= ENCLOSURE_RADIUS
              and row["seconds"] <= ENCLOSURE_SECONDS)
        verdicts.append((f"certified enclosure radius <= {ENCLOSURE_RADIUS:g} at n={ENCLOSURE_N} <= "
                         f"{ENCLOSURE_SECONDS:g} s", ok, row))
    for name, ok, row in verdicts:
        detail = row.get("error") or (f"{row.get('seconds', 0):.1f} s, digits {row.get('correct_digits')}, "
                                      f"radius {row.get('radius')}, {row.get('reason')}")
        print(f"{'PASS' if ok else 'FAIL'}  {name}  ({detail})")
    Path(args.out).write_text(json.dumps({"seed": SEED, "rows": rows}, indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
