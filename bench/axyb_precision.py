"""High-precision targets of issue #15: mixed-precision refinement of AX - YB = C (numeric/refine.py).

Targets (2 cores; FAIL printed when missed, never adjusted to what was measured):
* 50 correct digits, general and Hermitian: n = 16 <= 10 s, n = 64 <= 60 s.  "Correct" is checked
  against the exact solution at n <= 8 and against a 100-digit refinement above (its own run).
* certified ball enclosure (general problem) of radius <= 1e-40 at n = 32 <= 60 s.
Inputs: standard normal float64 data, ``numpy.random.default_rng(seed + n)``, seed 15 (printed).

Every measurement runs in a forked child, killed after twice its target (at least 20 s; or
``--budget`` seconds): a FAIL with the reason.  It reports wall time and CPU time (user + sys of
the child, all threads: less sensitive to a loaded machine).  A target line reads ``PASS`` when
the answer is right and the *wall* time meets the target; beside it, the verdict by wall time
and by CPU time.

    .venv/bin/python bench/axyb_precision.py            # every target
    .venv/bin/python bench/axyb_precision.py --quick    # n = 4 and 8 only (smoke test)
"""
from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import sys
import time
from pathlib import Path

# BLAS on one thread unless OPENBLAS_NUM_THREADS says otherwise (as bench/dqsys.py does): the
# products here are 4n x 4n real blocks, where spinning BLAS threads on a shared machine cost
# more than they give (n = 64 general: 3.6 s CPU on one thread, 12 s CPU and 20 s wall on two).
BLAS_THREADS = os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from dqverify.numeric import FLOAT64, DQMatrix  # noqa: E402
from dqverify.numeric.agreement import agreement_digits  # noqa: E402
from dqverify.numeric.refine import DENSE_HERMITIAN_MAX, refine_axyb  # noqa: E402

SEED = 15
DIGITS_TARGETS = {16: 10.0, 64: 60.0}         # n -> seconds, 50 correct digits
ENCLOSURE_N, ENCLOSURE_SECONDS, ENCLOSURE_RADIUS = 32, 60.0, 1e-40
EXACT_MAX_N = 8
BUDGET_FACTOR = 2.0                           # a measurement gets twice its target (at least 20 s), its reference as much again


def problem(n: int):
    rng = np.random.default_rng(SEED + n)
    return tuple(DQMatrix(rng.standard_normal((8, n, n)), FLOAT64) for _ in range(3))


def _cpu() -> float:
    t = os.times()
    return t.user + t.system


def correct_digits(result, A, B, C, hermitian):
    """Digits of the refined X, Y against an independent reference: the exact solver over Q
    (n <= 8), else a separate 100-digit refinement (its time is not counted)."""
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


def measure(n: int, hermitian: bool, enclose: bool = False) -> dict:
    A, B, C = problem(n)
    wall, cpu = time.perf_counter(), _cpu()
    try:
        result = refine_axyb(A, B, C, hermitian=hermitian, digits=50, enclose=enclose)
    except Exception as exc:               # a failed measurement is a FAIL, with the reason
        return {"n": n, "hermitian": hermitian, "error": f"{type(exc).__name__}: {exc}"}
    seconds, cpu_seconds = time.perf_counter() - wall, _cpu() - cpu
    row = {"n": n, "hermitian": hermitian, "seconds": seconds, "cpu_seconds": cpu_seconds,
           "converged": result.converged, "reason": result.reason, "steps": result.iterations,
           "inner": sum(result.inner_iterations), "digits_estimate": result.digits_estimate,
           "method": result.method}
    if enclose:
        row["radius"] = result.enclosure.radius if result.enclosure else None
        row["enclosure_reason"] = result.enclosure_reason
    else:
        row["correct_digits"], row["checked_against"] = correct_digits(result, A, B, C, hermitian)
    return row


def _child(queue, args):
    queue.put(measure(*args))


def budget_for(n: int, enclose: bool = False) -> float:
    """Seconds a measurement may take before it is killed: twice its target, at least 20 s."""
    target = ENCLOSURE_SECONDS if enclose else DIGITS_TARGETS.get(n, 10.0)
    return max(20.0, BUDGET_FACTOR * target)


def run(n: int, hermitian: bool, enclose: bool = False, budget: float | None = None) -> dict:
    """``measure`` in a forked child, killed (by its own pid) when it runs out of its budget; the
    reference run (exact at n <= 8, 100 digits above) gets the same budget again, at least 120 s."""
    budget = budget_for(n, enclose) if budget is None else budget
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_child, args=(queue, (n, hermitian, enclose)))
    child.start()
    limit = budget + (0.0 if enclose else max(budget, 120.0))      # the reference's own allowance
    try:
        row = queue.get(timeout=limit)
    except Exception:
        why = f"no answer within the budget of {limit:.0f} s (measurement and reference); killed"
        if hermitian and n ** 2 * 8 - 4 * n > DENSE_HERMITIAN_MAX and not _hermitian_preconditioned():
            why += ("; the Hermitian corrections ran unpreconditioned CG (numeric.axyb_structured has no "
                    "HermitianEigen)")
        row = {"n": n, "hermitian": hermitian, "error": why}
    finally:
        if child.is_alive():
            child.kill()
        child.join()
    return row


def _hermitian_preconditioned() -> bool:
    from dqverify.numeric import axyb_structured

    return getattr(axyb_structured, "HermitianEigen", None) is not None


def verdict(row: dict, seconds: float, enclose: bool = False) -> tuple[bool, str]:
    if "error" in row:
        return False, row["error"]
    if enclose:
        right = row.get("radius") is not None and row["radius"] <= ENCLOSURE_RADIUS
        what = f"radius {row.get('radius')}" + (f" ({row['enclosure_reason']})" if not right else "")
    else:
        right = row["converged"] and (row["correct_digits"] or 0) >= 50
        what = (f"{row['correct_digits'] if row['correct_digits'] is None else round(row['correct_digits'], 1)} "
                f"correct digits vs {row['checked_against']}" + ("" if row["converged"] else f"; {row['reason']}"))
    wall_ok, cpu_ok = row["seconds"] <= seconds, row["cpu_seconds"] <= seconds
    detail = (f"wall {row['seconds']:.1f} s {'PASS' if wall_ok else 'FAIL'}, "
              f"cpu {row['cpu_seconds']:.1f} s {'PASS' if cpu_ok else 'FAIL'}; {what}; {row['steps']} steps")
    return right and wall_ok, detail


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--budget", type=float, default=None,
                        help="seconds per measurement (default: twice its target, at least 20 s)")
    parser.add_argument("--out", default=str(ROOT / "bench" / "precision-results.json"))
    args = parser.parse_args(argv)
    sizes = [4, 8] if args.quick else [8, 16, 64]
    rows, verdicts = [], []
    print(f"seed {SEED}, load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs, "
          f"OPENBLAS_NUM_THREADS={BLAS_THREADS}", file=sys.stderr)
    for hermitian in (False, True):
        for n in sizes:
            print(f"refine {'hermitian' if hermitian else 'general'} n={n} ...", file=sys.stderr, flush=True)
            row = run(n, hermitian, budget=args.budget)
            rows.append(row)
            print(json.dumps(row, default=str))
            if n in DIGITS_TARGETS:
                ok, detail = verdict(row, DIGITS_TARGETS[n])
                verdicts.append((f"50 digits {'hermitian' if hermitian else 'general'} n={n} <= "
                                 f"{DIGITS_TARGETS[n]:g} s", ok, detail))
    if not args.quick:
        print(f"enclosure n={ENCLOSURE_N} ...", file=sys.stderr, flush=True)
        row = run(ENCLOSURE_N, False, enclose=True, budget=args.budget)
        rows.append(row)
        print(json.dumps(row, default=str))
        ok, detail = verdict(row, ENCLOSURE_SECONDS, enclose=True)
        verdicts.append((f"certified enclosure radius <= {ENCLOSURE_RADIUS:g} at n={ENCLOSURE_N} <= "
                         f"{ENCLOSURE_SECONDS:g} s", ok, detail))
    for name, ok, detail in verdicts:
        print(f"{'PASS' if ok else 'FAIL'}  {name}  ({detail})")
    Path(args.out).write_text(json.dumps({"seed": SEED, "load_average": os.getloadavg()[0], "openblas_threads": BLAS_THREADS,
                                          "cpus": os.cpu_count(), "rows": rows},
                                         indent=1, default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
