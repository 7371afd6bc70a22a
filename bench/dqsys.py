"""Benchmark: solvers of AX = B, XC = D (paper dqsys, issue #21) against their targets.

Measured in one run, on this machine, with seeded inputs (``np.random.default_rng([SEED, n])``);
m = n = k = l throughout:

1. the structured float64 solver (:func:`numeric.dqsys_structured.solve_dqsys_structured`) at
   n in {32, 64, 128}: A, C, X standard normal, B = AX, D = XC (consistent, A_0 invertible, so X is
   the unique solution), and B = AX + E with E standard normal (inconsistent: the least-squares
   solution): median wall and CPU time, LSQR iterations, relative residual, max |X - X_true|.  The
   row's time, which the target judges, is the slower of the two.
2. agreement with brute force at n in {2, ..., 6}: integer inputs in -3..3, one inconsistent instance
   with full-rank standard parts and one with both standard parts of rank n - 1 (n >= 2), each solved
   by the structured float64 solver and by the exact minimal-norm solution of the real 8n^2-unknown
   system over Q (:func:`numeric.dqsys_solve.exact_minimal_norm`); the largest relative difference.
3. 50 correct digits at n = 16: integer A, C, X (entries -3..3; A_0 has exact quaternion rank 16, so
   X is the unique solution), B = AX, D = XC, solved in ``mp_tier(60)`` (refinement with exact
   residuals); time and the digits of agreement with the exact X.
4. eta-Hermitian float64 at n = 64 (eta = j): A = H G with G, H standard normal eta-Hermitian and
   B = A H (consistent; the solution H is unique when A_0 is invertible), and B + (E + E^{eta*}) / 2
   (inconsistent): time, iterations, max |X - H|; the row's time is the slower of the two.

BLAS runs single-threaded unless ``OPENBLAS_NUM_THREADS`` is set (:data:`BLAS_THREADS`, recorded).
Every repeat time is recorded; the reported value is the median.  Each measurement first solves a tiny
problem of the same kind, untimed.  Targets are constants of this script (TARGETS) and are never adjusted
to the measurement: a missed target is FAIL; one whose measurement this run did not make (--quick) is
SKIPPED.  Writes ``dqsys-results.json`` (atomically) into ``--out`` (default bench/).  Run: ``make bench``.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

#: BLAS threads, unless the environment says otherwise (read when numpy loads, so set before it).  On
#: 2 cores shared with other work, OpenBLAS's second thread spins against the other processes: at
#: load 3, n = 128 took 8.6 s with two threads and 1.5 s with one.  The setting is recorded.
BLAS_THREADS = os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

SCHEMA = "dqverify.dqsys-bench/1"
SEED = 21_000_000
STRUCTURED_SIZES = (32, 64, 128)
BRUTE_SIZES = (2, 3, 4, 5, 6)
DIGITS_SIZE, DIGITS_DPS, DIGITS_WANTED = 16, 60, 50
ETA_SIZE, ETA = 64, "j"
QUICK_STRUCTURED, QUICK_BRUTE = (32,), (2, 3)
REPEATS = {32: 5, 64: 3, 128: 3}

STRUCTURED_128_MAX_S = 5.0
BRUTE_MAX_REL = 1e-10
DIGITS_16_MAX_S = 10.0
ETA_64_MAX_S = 5.0

TARGETS = (
    ("structured128", "structured float64 solve at n = 128", f"<= {STRUCTURED_128_MAX_S:g} s"),
    ("brute6", "structured float64 against brute force over Q, n <= 6", f"<= {BRUTE_MAX_REL:g} relative"),
    ("digits16", f"{DIGITS_WANTED} correct digits at n = {DIGITS_SIZE} (mp)", f"<= {DIGITS_16_MAX_S:g} s"),
    ("eta64", f"eta-Hermitian float64 solve at n = {ETA_SIZE}", f"<= {ETA_64_MAX_S:g} s"),
)


def log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _median_time(run, repeats: int) -> tuple[float, list[float], object, float]:
    """Median wall time, every wall time, the last result, and the median CPU time of this process
    (a CPU time far below the wall time means the machine was busy)."""
    times, cpu, result = [], [], None
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        result = run()
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    return statistics.median(times), times, result, statistics.median(cpu)


def _normal(rng, n: int):
    from dqverify.numeric import FLOAT64, DQMatrix
    return DQMatrix(rng.standard_normal((8, n, n)), FLOAT64)


def _warm_up() -> None:
    from dqverify.numeric.dqsys_structured import solve_dqsys_structured
    rng = np.random.default_rng([SEED, 0])
    A, C, X = (_normal(rng, 2) for _ in range(3))
    solve_dqsys_structured(A, A @ X, C, X @ C)


def measure_structured(n: int, repeats: int) -> dict:
    """Consistent (B = AX, D = XC: X is the unique solution) and inconsistent (B = AX + E, E standard
    normal: the least-squares solution) at size n; the row's time is the slower of the two."""
    from dqverify.numeric.dqsys_structured import solve_dqsys_structured
    rng = np.random.default_rng([SEED, n])
    A, C, X = (_normal(rng, n) for _ in range(3))
    B, D = A @ X, X @ C
    E = _normal(rng, n)
    row: dict = {"n": n}
    for kind, rhs in (("consistent", B), ("inconsistent", B + E)):
        median, times, s, cpu = _median_time(lambda: solve_dqsys_structured(A, rhs, C, D), repeats)
        row[kind] = {"seconds": median, "times": times, "cpu_seconds": cpu, "iterations": s.details["iterations"],
                     "converged": s.details["converged"], "strategy": s.details["strategy"],
                     "relative_residual": s.relative_residual}
        if kind == "consistent":
            row[kind]["max_error"] = s.X.max_abs_difference(X)
    row["seconds"] = max(row["consistent"]["seconds"], row["inconsistent"]["seconds"])
    row["converged"] = row["consistent"]["converged"] and row["inconsistent"]["converged"]
    row["iterations"] = row["inconsistent"]["iterations"]
    return row


def _low_rank_integer(rng, n: int, rank: int):
    from dqverify.numeric import EXACT, DQMatrix
    F, G = DQMatrix.random_integer(n, rank, rng, bound=3), DQMatrix.random_integer(rank, n, rng, bound=3)
    standard = (F.standard @ G.standard).data
    dual = DQMatrix.random_integer(n, n, rng, bound=3).data[4:]
    return DQMatrix(EXACT.asarray(np.concatenate([standard, dual])), EXACT)


def measure_brute(n: int) -> dict:
    from dqverify.numeric import EXACT, FLOAT64, DQMatrix
    from dqverify.numeric.dqsys_solve import exact_minimal_norm
    from dqverify.numeric.dqsys_structured import solve_dqsys_structured
    rng = np.random.default_rng([SEED, 1000 + n])
    rows = []
    for kind, rank in (("full rank, inconsistent", n), ("both standard parts of rank n - 1", max(n - 1, 1))):
        A, C = _low_rank_integer(rng, n, rank), _low_rank_integer(rng, n, rank)
        B, D = (DQMatrix.random_integer(n, n, rng, EXACT, bound=3) for _ in range(2))
        start = time.perf_counter()
        truth = exact_minimal_norm(A, B, C, D)
        exact_seconds = time.perf_counter() - start
        start = time.perf_counter()
        s = solve_dqsys_structured(*(M.to_tier(FLOAT64) for M in (A, B, C, D)))
        seconds = time.perf_counter() - start
        t = np.array(truth.to_tier(FLOAT64).data, dtype=float)
        rel = float(np.max(np.abs(np.asarray(s.X.data) - t)) / max(np.max(np.abs(t)), 1e-300))
        rows.append({"n": n, "kind": kind, "rel_difference": rel, "structured_seconds": seconds,
                     "exact_seconds": exact_seconds, "iterations": s.details["iterations"],
                     "strategy": s.details["strategy"]})
    return {"n": n, "rows": rows, "rel_difference": max(r["rel_difference"] for r in rows)}


def measure_digits() -> dict:
    from dqverify.numeric import EXACT, DQMatrix, mp_tier
    from dqverify.numeric.agreement import agreement_digits
    from dqverify.numeric.dqsys_structured import solve_dqsys_structured
    from dqverify.numeric.qlinalg import quaternion_rank
    n = DIGITS_SIZE
    rng = np.random.default_rng([SEED, 2000 + n])
    A, C, X = (DQMatrix.random_integer(n, n, rng, EXACT, bound=3) for _ in range(3))
    rank = quaternion_rank(A.standard)                     # exact: n means X is the unique solution
    tier = mp_tier(DIGITS_DPS)
    W = DQMatrix.random_integer(2, 2, rng, EXACT, bound=3)            # warm-up on the same kind, untimed
    solve_dqsys_structured(*(M.to_tier(tier) for M in (W, W @ W, W, W @ W)))
    inputs = tuple(M.to_tier(tier) for M in (A, A @ X, C, X @ C))
    start = time.perf_counter()
    s = solve_dqsys_structured(*inputs)
    seconds = time.perf_counter() - start
    return {"n": n, "dps": DIGITS_DPS, "seconds": seconds, "digits": agreement_digits(s.X, X),
            "exact_rank_A0": rank, "refinements": s.details["refinements"], "iterations": s.details["iterations"],
            "converged": s.details["converged"]}


def measure_eta(repeats: int) -> dict:
    from dqverify.numeric.dqsys_structured import solve_dqsys_structured
    n = ETA_SIZE
    rng = np.random.default_rng([SEED, 3000 + n])
    G, H = (_normal(rng, n) for _ in range(2))
    G, H = ((M + M.eta_conjugate(ETA)).scale(0.5) for M in (G, H))
    A = H @ G
    B = A @ H
    B = (B + B.eta_conjugate(ETA)).scale(0.5)             # eta-Hermitian to rounding, now exactly
    E = _normal(rng, n)
    row: dict = {"n": n, "eta": ETA}
    for kind, rhs in (("consistent", B), ("inconsistent", B + (E + E.eta_conjugate(ETA)).scale(0.5))):
        median, times, s, cpu = _median_time(lambda: solve_dqsys_structured(A, rhs, eta=ETA), repeats)
        row[kind] = {"seconds": median, "times": times, "cpu_seconds": cpu, "iterations": s.details["iterations"],
                     "converged": s.details["converged"], "relative_residual": s.relative_residual,
                     "eta_hermitian": s.X.eta_conjugate(ETA) == s.X}
        if kind == "consistent":
            row[kind]["max_error"] = s.X.max_abs_difference(H)
    row["seconds"] = max(row["consistent"]["seconds"], row["inconsistent"]["seconds"])
    row["converged"] = row["consistent"]["converged"] and row["inconsistent"]["converged"]
    row["iterations"] = row["inconsistent"]["iterations"]
    return row


def _verdict(ok: bool | None) -> str:
    return "SKIPPED" if ok is None else ("PASS" if ok else "FAIL")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="bench/dqsys.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="n = 32 and brute force at n <= 3 only (smoke test)")
    parser.add_argument("--out", type=Path, default=HERE, help="output directory (default bench/)")
    parser.add_argument("--strict", action="store_true", help="exit 1 when any target is FAIL")
    args = parser.parse_args(argv)
    from dqverify.cli.files import write_atomic

    _warm_up()
    results: dict = {"schema": SCHEMA, "python": platform.python_version(), "machine": platform.machine(),
                     "cpus": os.cpu_count(), "openblas_threads": BLAS_THREADS, "seed": SEED, "quick": args.quick}
    log(f"OPENBLAS_NUM_THREADS={BLAS_THREADS} (set it to change the BLAS threads of this benchmark)")
    structured = []
    for n in (QUICK_STRUCTURED if args.quick else STRUCTURED_SIZES):
        log(f"structured float64, n = {n} ...")
        structured.append(measure_structured(n, 1 if args.quick else REPEATS[n]))
    brute = []
    for n in (QUICK_BRUTE if args.quick else BRUTE_SIZES):
        log(f"structured against brute force over Q, n = {n} ...")
        brute.append(measure_brute(n))
    digits = None if args.quick else measure_digits()
    if digits is not None:
        log(f"{DIGITS_WANTED} digits at n = {DIGITS_SIZE} ... done")
    eta = None if args.quick else measure_eta(3)
    results.update(structured=structured, brute_force=brute, digits=digits, eta=eta)

    by_n = {row["n"]: row for row in structured}
    row128 = by_n.get(128)
    checks = {
        "structured128": None if row128 is None else (row128["seconds"] <= STRUCTURED_128_MAX_S and row128["converged"]
                                                      and row128["consistent"]["relative_residual"] < 1e-10),
        "brute6": None if not brute or args.quick else max(r["rel_difference"] for r in brute) <= BRUTE_MAX_REL,
        "digits16": None if digits is None else (digits["seconds"] <= DIGITS_16_MAX_S
                                                 and digits["digits"] >= DIGITS_WANTED
                                                 and digits["exact_rank_A0"] == DIGITS_SIZE),
        "eta64": None if eta is None else (eta["seconds"] <= ETA_64_MAX_S and eta["converged"]
                                           and eta["consistent"]["eta_hermitian"] and eta["inconsistent"]["eta_hermitian"]),
    }
    measured = {
        "structured128": None if row128 is None else f"{row128['seconds']:.2f} s ({row128['iterations']} iterations)",
        "brute6": None if not brute else f"{max(r['rel_difference'] for r in brute):.2g} (n <= {brute[-1]['n']})",
        "digits16": None if digits is None else f"{digits['seconds']:.2f} s, {digits['digits']:.1f} digits",
        "eta64": None if eta is None else f"{eta['seconds']:.2f} s ({eta['iterations']} iterations)",
    }
    results["targets"] = [{"id": key, "what": what, "target": target, "measured": measured[key],
                           "verdict": _verdict(checks[key])} for key, what, target in TARGETS]

    print("dqsys structured float64 (m = n = k = l; consistent: B = AX, D = XC; inconsistent: B = AX + E):")
    print(f"  {'n':>4} {'kind':<13} {'seconds':>9} {'cpu s':>7} {'iterations':>10} {'rel. residual':>14} "
          f"{'max |X - X*|':>13}")
    for row in structured:
        for kind in ("consistent", "inconsistent"):
            r = row[kind]
            error = f"{r['max_error']:>13.2e}" if "max_error" in r else f"{'':>13}"
            print(f"  {row['n']:>4} {kind:<13} {r['seconds']:>9.3f} {r['cpu_seconds']:>7.2f} {r['iterations']:>10} "
                  f"{r['relative_residual']:>14.2e} {error}")
    print("structured float64 against the exact minimal-norm solution of the real system (brute force over Q):")
    for entry in brute:
        for row in entry["rows"]:
            print(f"  n = {row['n']}  {row['kind']:<36} rel. difference {row['rel_difference']:.2e}  "
                  f"({row['iterations']} iterations; exact {row['exact_seconds']:.2f} s)")
    if digits is not None:
        print(f"mp({DIGITS_DPS}) at n = {DIGITS_SIZE}: {digits['seconds']:.2f} s, {digits['digits']:.1f} digits "
              f"against the exact X ({digits['refinements']} refinements, {digits['iterations']} LSQR iterations)")
    if eta is not None:
        for kind in ("consistent", "inconsistent"):
            r = eta[kind]
            more = f", max |X - H| = {r['max_error']:.2e}" if "max_error" in r else ""
            print(f"eta-Hermitian ({ETA}) float64 at n = {ETA_SIZE}, {kind}: {r['seconds']:.2f} s (cpu "
                  f"{r['cpu_seconds']:.2f} s), {r['iterations']} iterations, rel. residual "
                  f"{r['relative_residual']:.2e}{more}")
    print("targets:")
    for target in results["targets"]:
        print(f"  [{target['verdict']:<7}] {target['what']}: {target['target']}; measured {target['measured']}")
    args.out.mkdir(parents=True, exist_ok=True)
    write_atomic(args.out / "dqsys-results.json", json.dumps(results, indent=1) + "\n")
    failed = any(t["verdict"] == "FAIL" for t in results["targets"])
    return 1 if args.strict and failed else 0


if __name__ == "__main__":
    sys.exit(main())
