"""Row 8 of ``make bench`` (issue #15): the structured AX - YB = C solver on every input kind.

Imported by ``bench/axyb.py`` (its worker runs :func:`run_kind_worker` in a fresh child, like
every other measurement there).  Input kinds, all float64 and seeded (``kind_seed``):

* ``full``: A, B, C standard normal, m = n = p (the kind of rows 1-3);
* ``rank``: A_st and B_st of quaternion rank n/2 (products of n x n/2 and n/2 x n standard normal
  factors), dual parts and C standard normal: inactive cells, least squares;
* ``ls``: m = p = 2n (A 2n x n, B n x 2n), standard normal: not onto, inconsistent;
* ``hermitian``: the inputs of ``full``, solved for the minimal-norm Hermitian least-squares solution
  (Algorithm 4.3, corrected (11)).

Per row: the median solve time of the dense solver (``solve_axyb`` / ``solve_axyb_hermitian``)
where it can run, of the structured solver, their ratio and relative difference, the structured
solver's iterations, ``converged``, true relative and normal-equation residuals, and the floor
ratio: solve time over one DQ product ``A @ B`` of the same instance.
"""
from __future__ import annotations

import math
import statistics
import time

import numpy as np

KINDS = ("full", "rank", "ls", "hermitian")
KIND_LABELS = {"full": "general, full rank", "rank": "general, A_st and B_st of rank n/2",
               "ls": "least squares, m = p = 2n", "hermitian": "Hermitian (Algorithm 4.3, corrected)"}
KIND_DENSE_SIZES = {"full": (4, 8), "rank": (4, 8), "ls": (4, 6), "hermitian": (4, 8)}
KIND_STRUCTURED_SIZES = {"full": (4, 8, 32, 64, 128), "rank": (4, 8, 32, 64, 128), "ls": (4, 6, 32, 64, 128),
                         "hermitian": (4, 8, 16, 32, 64, 128)}
QUICK_DENSE_SIZES = {kind: (4,) for kind in KINDS}
QUICK_STRUCTURED_SIZES = {"full": (4, 32), "rank": (4, 32), "ls": (4, 32), "hermitian": (4, 8)}
#: Iteration budget of the Hermitian rows, so that `make bench` ends in minutes: a row that runs out
#: reports converged = false, and its targets FAIL (the budget never makes a target pass).
HERMITIAN_MAXITER = {32: 20000, 64: 3000, 128: 500}
KIND_REPEATS = {"small": 3, "big": 1}         # n <= 16: 3 repeats; larger: 1
KIND_SEED_BASE = 21_500_000
FLOOR_SAMPLES = 5
FLOOR_MIN_SAMPLE_SECONDS = 0.02

# --- targets (never loosened: a miss is FAIL) -------------------------------------------------------
HERMITIAN_128_MAX_S = 10.0
RANK_128_MAX_S = 10.0
LS_128_MAX_S = 15.0
DENSE_AGREEMENT_MAX = 1e-10

KIND_TARGETS = (
    ("kinds_herm32", "Hermitian structured solve converged at n = 32", "converged"),
    ("kinds_herm64", "Hermitian structured solve converged at n = 64", "converged"),
    ("kinds_herm128", "Hermitian structured solve at n = 128", "converged, <= 10 s"),
    ("kinds_rank128", "general, A_st and B_st of rank n/2, at n = 128", "converged, <= 10 s"),
    ("kinds_ls128", "least squares m = p = 2n at n = 128", "converged, <= 15 s"),
    ("kinds_dense", "structured = dense on every kind where dense runs", "rel. difference <= 1e-10, converged"),
)


def kind_seed(kind: str, n: int) -> int:
    return KIND_SEED_BASE + 1000 * KINDS.index(kind) + n


def kind_inputs(kind: str, n: int, seed: int):
    """A, B, C of one input kind (float64, ``np.random.default_rng(seed)``, drawn in this order)."""
    from dqverify.numeric.matrices import DQMatrix, QMatrix
    from dqverify.numeric.tiers import FLOAT64
    rng = np.random.default_rng(seed)
    if kind in ("full", "hermitian"):
        return tuple(DQMatrix(rng.standard_normal((8, n, n)), FLOAT64) for _ in range(3))
    if kind == "ls":
        shapes = ((2 * n, n), (n, 2 * n), (2 * n, 2 * n))
        return tuple(DQMatrix(rng.standard_normal((8, *shape)), FLOAT64) for shape in shapes)
    if kind == "rank":
        r = max(1, n // 2)

        def low_rank():
            left = QMatrix(rng.standard_normal((4, n, r)), FLOAT64)
            right = QMatrix(rng.standard_normal((4, r, n)), FLOAT64)
            return DQMatrix(np.concatenate([(left @ right).data, rng.standard_normal((4, n, n))]), FLOAT64)
        A, B = low_rank(), low_rank()
        return A, B, DQMatrix(rng.standard_normal((8, n, n)), FLOAT64)
    raise ValueError(f"unknown input kind {kind!r}")


def kind_solver(kind: str, solver: str, maxiter: int | None):
    hermitian = kind == "hermitian"
    if solver == "dense":
        from dqverify.numeric.axyb import solve_axyb, solve_axyb_hermitian
        return solve_axyb_hermitian if hermitian else solve_axyb
    from dqverify.numeric.axyb_structured import solve_axyb_structured
    return lambda A, B, C: solve_axyb_structured(A, B, C, hermitian=hermitian, maxiter=maxiter)


def _floor(A, B) -> tuple[float, int]:
    t0 = time.perf_counter()
    _ = A @ B
    first = time.perf_counter() - t0
    loops = max(1, min(100000, math.ceil(FLOOR_MIN_SAMPLE_SECONDS / max(first, 1e-9))))
    samples = []
    for _s in range(FLOOR_SAMPLES):
        t0 = time.perf_counter()
        for _l in range(loops):
            _ = A @ B
        samples.append((time.perf_counter() - t0) / loops)
    return statistics.median(samples), loops


def run_kind_worker(spec: dict, helpers: dict) -> dict:
    """One (input kind, solver, n) measurement in this child process.  ``helpers``: the parent
    script's ``_digest``, ``_rss_mib``, ``_peak_mib``, ``_reset_peak``, ``_rel_residual_float``, ``_jsonable``."""
    import traceback

    kind, solver, n, repeats = spec["input"], spec["solver"], spec["n"], spec["repeats"]
    record = {"kind": "inputkind", "input": kind, "solver": solver, "n": n, "seed": spec["seed"],
              "repeats": repeats, "maxiter": spec.get("maxiter"), "status": "ok"}
    try:
        solve = kind_solver(kind, solver, spec.get("maxiter"))
        A, B, C = kind_inputs(kind, n, spec["seed"])
        record["input_digest"] = helpers["_digest"](A, B, C)
        record["shapes"] = [list(A.shape), list(B.shape), list(C.shape)]
        solve(*kind_inputs(kind, 2, spec["warmup_seed"]))                # warm-up, untimed
        record["baseline_rss_mib"] = helpers["_rss_mib"]()
        record["peak_reset"] = helpers["_reset_peak"]()
        times, result = [], None
        for _r in range(repeats):
            t0 = time.perf_counter()
            result = solve(A, B, C)
            times.append(time.perf_counter() - t0)
        record["peak_rss_mib"] = helpers["_peak_mib"]()
        record["times"] = times
        record["median"] = statistics.median(times)
        record["min"], record["max"] = min(times), max(times)
        record["floor_median"], record["floor_loops"] = _floor(A, B)
        record["rel_residual"] = helpers["_rel_residual_float"](A, B, C, result.X, result.Y)
        details = dict(result.details or {})
        if solver == "structured":
            for key in ("iterations", "converged", "relative_residual", "normal_residual", "stop_reason", "strategy"):
                record[key] = helpers["_jsonable"](details.get(key))
            record["phases"] = helpers["_jsonable"](details.get("phases"))
        if spec.get("save"):
            np.savez(spec["save"], X=np.asarray(result.X.data, dtype=np.float64),
                     Y=np.asarray(result.Y.data, dtype=np.float64))
    except Exception as exc:                                              # reported, not raised
        record.update(status="error", error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc(limit=8))
        record.setdefault("times", [])
    return record


def kind_jobs(quick: bool, warmup_seed: int) -> list[tuple[dict, str]]:
    dense_sizes = QUICK_DENSE_SIZES if quick else KIND_DENSE_SIZES
    structured_sizes = QUICK_STRUCTURED_SIZES if quick else KIND_STRUCTURED_SIZES
    jobs = []
    for kind in KINDS:
        for solver, sizes in (("dense", dense_sizes[kind]), ("structured", structured_sizes[kind])):
            for n in sizes:
                maxiter = HERMITIAN_MAXITER.get(n) if (kind == "hermitian" and solver == "structured") else None
                repeats = 1 if quick or n > 16 else KIND_REPEATS["small"]
                spec = {"kind": "inputkind", "problem": f"{kind}-{solver}", "input": kind, "solver": solver,
                        "n": n, "seed": kind_seed(kind, n), "warmup_seed": warmup_seed, "repeats": repeats,
                        "maxiter": maxiter}
                jobs.append((spec, f"{KIND_LABELS[kind]}: {solver} n={n}"))
    return jobs


def _rel_difference(dense: dict | None, structured: dict | None) -> float | None:
    if not dense or not structured or dense.get("status") != "ok" or structured.get("status") != "ok":
        return None
    if dense.get("input_digest") != structured.get("input_digest"):
        raise RuntimeError("dense and structured saw different inputs")
    d, s = np.load(dense["_save"]), np.load(structured["_save"])
    ref = math.sqrt(float(np.sum(d["X"] ** 2) + np.sum(d["Y"] ** 2)))
    diff = math.sqrt(float(np.sum((s["X"] - d["X"]) ** 2) + np.sum((s["Y"] - d["Y"]) ** 2)))
    return diff / ref if ref > 0 else diff


def kind_rows(records: dict) -> list[dict]:
    """One row per (input kind, n): both solvers side by side.  ``records[(kind, solver, n)]``."""
    rows = []
    sizes = sorted({(k, n) for (k, _s, n) in records}, key=lambda kn: (KINDS.index(kn[0]), kn[1]))
    for kind, n in sizes:
        d, s = records.get((kind, "dense", n)), records.get((kind, "structured", n))
        dm = (d or {}).get("median") if (d or {}).get("status") == "ok" else None
        sm = (s or {}).get("median") if (s or {}).get("status") == "ok" else None
        floor = (s or d or {}).get("floor_median")
        rows.append({"input": kind, "n": n, "dense_median": dm, "structured_median": sm,
                     "dense_over_structured": dm / sm if dm and sm else None,
                     "rel_difference": _rel_difference(d, s), "floor_median": floor,
                     "structured_over_floor": sm / floor if sm and floor else None,
                     "dense_over_floor": dm / floor if dm and floor else None,
                     "iterations": (s or {}).get("iterations"), "converged": (s or {}).get("converged"),
                     "normal_residual": (s or {}).get("normal_residual"),
                     "relative_residual": (s or {}).get("relative_residual"),
                     "maxiter": (s or {}).get("maxiter"),
                     "status": {"dense": (d or {}).get("status"), "structured": (s or {}).get("status")}})
    return rows


def kind_targets(rows: list[dict], quick: bool, fmt_time, fmt_num) -> list[dict]:
    by = {(r["input"], r["n"]): r for r in rows}
    out = []
    for tid, label, target in KIND_TARGETS:
        verdict, measured, value = None, None, {}
        if tid == "kinds_dense":
            compared = [r for r in rows if r["status"]["dense"] is not None]      # dense was run here
            if not compared:
                verdict, measured = "SKIPPED", "not measured"
            else:
                bad = [r for r in compared if r["rel_difference"] is None or r["rel_difference"] > DENSE_AGREEMENT_MAX
                       or r["converged"] is not True]
                worst = max((r["rel_difference"] for r in compared if r["rel_difference"] is not None), default=None)
                value = {"worst_rel_difference": worst, "rows": len(compared), "failing": len(bad)}
                verdict = "PASS" if compared and not bad else "FAIL"
                measured = f"worst {fmt_num(worst, 2)} over {len(compared)} rows" + (
                    f"; {len(bad)} failing: " + ", ".join(f"{r['input']} n={r['n']}" for r in bad) if bad else "")
        else:
            kind, n, limit = {"kinds_herm32": ("hermitian", 32, None), "kinds_herm64": ("hermitian", 64, None),
                              "kinds_herm128": ("hermitian", 128, HERMITIAN_128_MAX_S),
                              "kinds_rank128": ("rank", 128, RANK_128_MAX_S),
                              "kinds_ls128": ("ls", 128, LS_128_MAX_S)}[tid]
            row = by.get((kind, n))
            if row is None:
                verdict, measured = ("SKIPPED", "not measured (--quick)") if quick else ("FAIL", "no measurement")
            elif row["structured_median"] is None:
                verdict, measured = "FAIL", f"structured: {row['status']['structured']}"
            else:
                t, conv = row["structured_median"], row["converged"] is True
                value = {"median_seconds": t, "converged": row["converged"], "iterations": row["iterations"],
                         "normal_residual": row["normal_residual"]}
                ok = conv and (limit is None or t <= limit)
                verdict = "PASS" if ok else "FAIL"
                measured = (f"{fmt_time(t)}, {row['iterations']} it., "
                            + ("converged" if conv else f"NOT converged (normal res. {fmt_num(row['normal_residual'], 2)}"
                               + (f", budget {row['maxiter']} it." if row.get("maxiter") else "") + ")"))
        out.append({"id": tid, "label": label, "target": target, "measured": measured, "verdict": verdict,
                    "value": value})
    return out


def print_kinds(rows: list[dict], fmt_time, fmt_num) -> None:
    print("\n8. every input kind (issue #15): dense vs structured, float64 (floor = one A @ B of the instance)")
    print(f"{'input':>10} {'n':>4}  {'dense':>9}  {'structured':>10}  {'d/s':>7}  {'rel. diff':>9}  {'iter':>6}  "
          f"{'conv':>5}  {'normal res':>10}  {'rel. res':>8}  {'floor':>9}  {'solve/floor':>11}")
    for r in rows:
        conv = "-" if r["converged"] is None else ("yes" if r["converged"] else "NO")
        print(f"{r['input']:>10} {r['n']:>4}  {fmt_time(r['dense_median']):>9}  {fmt_time(r['structured_median']):>10}  "
              f"{fmt_num(r['dense_over_structured'], 3):>7}  {fmt_num(r['rel_difference'], 2):>9}  "
              f"{fmt_num(r['iterations'], 6):>6}  {conv:>5}  {fmt_num(r['normal_residual'], 2):>10}  "
              f"{fmt_num(r['relative_residual'], 2):>8}  {fmt_time(r['floor_median']):>9}  "
              f"{fmt_num(r['structured_over_floor'], 4):>11}")
