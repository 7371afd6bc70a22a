"""Benchmark: solvers of AX - YB = C (paper axyb) against their targets.

Measured in one run, on this machine, with seeded inputs (``np.random.default_rng(seed)``, every
seed recorded in the output); the same seed gives the same inputs to every solver at one size:

1. dense vs structured float64 at m = n = p in {4, 8, 12, 16} (standard normal A, B, C):
   median time of :func:`numeric.axyb.solve_axyb` and of
   :func:`numeric.axyb_structured.solve_axyb_structured`, their ratio, and the relative difference
   ``||(X_s, Y_s) - (X_d, Y_d)|| / ||(X_d, Y_d)||`` (Frobenius over all 8 components, X and Y
   together), which shows whether the two give the same (minimal-norm) solution.
2. the structured solver alone at n in {32, 64, 128, 256}: median time, iterations, final
   relative residual.
3. the "floor": median time of one float64 dual quaternion matrix product ``A @ B`` (n x n) at
   every size, and each solve's time divided by it.
4. the exact tier (python-flint rationals) against the dense mpmath tier (``mp_tier(50)``) at
   n in {2, 4} (integer entries in -3..3), and the exact tier alone at n in {6, 8}.
5. peak memory: every measurement runs in a fresh child process (this script with a hidden
   ``--worker`` argument); the child reports its resident set after imports and input
   construction (baseline) and its peak resident set during the solves (VmHWM, reset after
   the baseline through /proc/self/clear_refs where the kernel allows it).
6. wall time of ``dqverify check`` and ``dqverify check --quick`` (run from the project root,
   output discarded; exit code and number of claims recorded).
7. the whole ``dqverify solve`` command (issue #20) at n = 8 (general and Hermitian) and n = 64
   (general), float64 tier, default reference, on the float inputs of rows 1/2 written as
   17-digit decimals: its wall time beside the in-process solve of the same file (the solver the
   command picks, in a warm child) and the start-up (the command on a 1 x 1 problem with
   ``--reference none``); the agreement field the command reported is recorded.

Every repeat time is recorded; the reported value is the median (statistics.median, the mean of
the two middle values for an even count).  Each child first solves a tiny problem of the same
kind, untimed, so lazy imports and BLAS start-up are not in the first repeat.

Targets are constants of this script (TARGETS) and are never adjusted to the measurement; a missed target is
FAIL, a target whose measurement this run did not make (--quick, --skip-check) is SKIPPED.

Writes ``results.json`` and ``axyb.png`` (atomically) into ``--out`` (default bench/).
Run: ``make bench``.
"""
from __future__ import annotations

import argparse
import hashlib
import io
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))


def _load_kinds():
    """bench/axyb_kinds.py (row 8), loaded by path: bench/ is not a package."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("axyb_kinds", HERE / "axyb_kinds.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


axyb_kinds = _load_kinds()

SCHEMA = "dqverify.axyb-bench/1"

# --- sizes, seeds, repeats ----------------------------------------------------------------------

DENSE_SIZES = (4, 8, 12, 16)          # dense vs structured, m = n = p
BIG_SIZES = (32, 64, 128, 256)        # structured alone
EXACT_MP_SIZES = (2, 4)               # exact vs mp(50) dense
EXACT_ONLY_SIZES = (6, 8)             # exact alone
QUICK_DENSE_SIZES, QUICK_BIG_SIZES, QUICK_EXACT_MP_SIZES, QUICK_EXACT_ONLY_SIZES = (4, 8), (32,), (2,), ()
MP_DPS = 50
EXACT_BOUND = 3                       # integer entries drawn from -3..3

#: Seeds of the inputs at size n (float64: A, B, C standard normal in that order; the floor is
#: A @ B of the same inputs).  The warm-up problem (n = 2, or n = 1 for exact/mp) has its own seed.
FLOAT_SEED_BASE = 20_700_000
EXACT_SEED_BASE = 20_800_000
WARMUP_SEED = 20_999_999


def float_seed(n: int) -> int:
    return FLOAT_SEED_BASE + n


def exact_seed(n: int) -> int:
    return EXACT_SEED_BASE + n


DEFAULT_REPEATS = {"dense": 5, "structured": 5, "floor": 7, "check": 1}
DEFAULT_BIG_REPEATS = (3, 3, 3, 1)                    # one per BIG_SIZES entry
DEFAULT_EXACT_REPEATS = {2: 5, 4: 3, 6: 3, 8: 3}
DEFAULT_MP_REPEATS = {2: 3, 4: 1}
QUICK_REPEATS = 2
FLOOR_MIN_SAMPLE_SECONDS = 0.02       # one floor sample loops the product until it takes this long

# --- targets (never loosened: a miss is FAIL) ----------------------------------------------------

SPEEDUP_MIN = 100.0                   # dense / structured at n = 16
REL_DIFF_MAX = 1e-10
STRUCTURED_128_MAX_S = 10.0
STRUCTURED_256_MAX_S = 60.0
STRUCTURED_256_MAX_PEAK_MIB = 2048.0  # absolute peak RSS of the child process
FLOOR_RATIO_128_MAX = 300.0
EXACT_8_MAX_S = 2.0
CHECK_FULL_MAX_S = 120.0
CHECK_QUICK_MAX_S = 20.0
COMMAND_RATIO_MAX = 3.0               # whole `solve` command / (in-process solve + start-up)

#: The whole `dqverify solve` command (row 7): (problem, n), float inputs of seed float_seed(n).
COMMAND_ROWS = (("axyb", 8), ("axyb-hermitian", 8), ("axyb", 64))
QUICK_COMMAND_ROWS = (("axyb", 8),)
DEFAULT_COMMAND_REPEATS = 3
STARTUP_REPEATS = 5

TARGETS = (
    ("speedup16", "structured over dense float64 at n = 16, equal accuracy",
     ">= 100x faster (and rel. difference <= 1e-10)"),
    ("structured128", "structured solve at n = 128", "<= 10 s"),
    ("structured256", "structured solve at n = 256", "<= 60 s, peak memory <= 2 GiB"),
    ("floor128", "solve time over one DQ product at n = 128", "<= 300"),
    ("exact8", "exact minimal-norm solution at n = 8", "<= 2 s"),
    ("check_full", "full `dqverify check`", "<= 120 s"),
    ("check_quick", "`dqverify check --quick`", "<= 20 s"),
    ("command8", "whole `solve axyb --tier float64` at n = 8", "<= 3x (solve + start-up)"),
    ("command8h", "whole `solve axyb-hermitian --tier float64` at n = 8", "<= 3x (solve + start-up)"),
    ("command64", "whole `solve axyb --tier float64` at n = 64", "<= 3x (solve + start-up)"),
)
#: target id -> the command row it judges
COMMAND_TARGETS = {"command8": ("axyb", 8), "command8h": ("axyb-hermitian", 8), "command64": ("axyb", 64)}

MIB = 1024.0 * 1024.0


def log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


# =================================================================================================
# worker: one measurement in a fresh process
# =================================================================================================

def _proc_status_kib(key: str) -> float | None:
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith(key + ":"):
                    return float(line.split()[1])
    except OSError:
        pass
    return None


def _rss_mib() -> float | None:
    kib = _proc_status_kib("VmRSS")
    return None if kib is None else kib / 1024.0


def _peak_mib() -> float:
    kib = _proc_status_kib("VmHWM")
    if kib is None:
        import resource
        kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss      # KiB on Linux
    return kib / 1024.0


def _reset_peak() -> bool:
    """Reset VmHWM to the current RSS (Linux >= 4.0); False when not possible."""
    try:
        with open("/proc/self/clear_refs", "w") as fh:
            fh.write("5")
        return True
    except OSError:
        return False


def _float_inputs(n: int, seed: int):
    from dqverify.numeric.matrices import DQMatrix
    from dqverify.numeric.tiers import FLOAT64
    rng = np.random.default_rng(seed)
    return tuple(DQMatrix(rng.standard_normal((8, n, n)), FLOAT64) for _ in range(3))


def _exact_inputs(n: int, seed: int):
    from dqverify.numeric.matrices import DQMatrix
    from dqverify.numeric.tiers import EXACT
    rng = np.random.default_rng(seed)
    return tuple(DQMatrix.random_integer(n, n, rng, EXACT, bound=EXACT_BOUND) for _ in range(3))


def _digest(*matrices) -> str:
    """Fingerprint of the inputs (the parent checks that compared solvers saw the same ones)."""
    h = hashlib.sha256()
    for M in matrices:
        h.update(repr(M.shape).encode())
        if M.data.dtype == object:
            h.update(repr(M.to_fraction_lists()).encode())
        else:
            h.update(np.ascontiguousarray(M.data).tobytes())
    return h.hexdigest()[:16]


def _jsonable(value, depth: int = 0):
    if depth > 4:
        return repr(value)
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else repr(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return _jsonable(float(value))
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist(), depth + 1) if value.size <= 10000 else f"<array {value.shape}>"
    if isinstance(value, dict):
        return {str(k): _jsonable(v, depth + 1) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v, depth + 1) for v in value]
    try:
        return float(value)
    except (TypeError, ValueError):
        return repr(value)


def _rel_residual_float(A, B, C, X, Y) -> float:
    """``||AX - YB - C||_{F^R} / ||C||_{F^R}``, computed the same way for every solver (in float64)."""
    from dqverify.numeric.matrices import DQMatrix
    from dqverify.numeric.tiers import FLOAT64
    if A.tier.name != "float64":
        A, B, C, X, Y = (DQMatrix(FLOAT64.asarray(M.data), FLOAT64) for M in (A, B, C, X, Y))
    R = A @ X - Y @ B - C
    return float(np.linalg.norm(R.data) / max(np.linalg.norm(C.data), 1e-300))


def _solver(kind: str):
    if kind == "structured":
        from dqverify.numeric.axyb_structured import solve_axyb_structured
        return lambda A, B, C: solve_axyb_structured(A, B, C, hermitian=False)
    from dqverify.numeric.axyb import solve_axyb
    return solve_axyb


def run_worker(spec: dict) -> dict:
    kind, n, seed, repeats = spec["kind"], spec["n"], spec["seed"], spec["repeats"]
    record = {"kind": kind, "n": n, "seed": seed, "repeats": repeats, "warmup_seed": WARMUP_SEED,
              "pid": os.getpid(), "status": "ok"}
    try:
        solve = None if kind == "floor" else _solver(kind)
    except ImportError as exc:
        record.update(status="unavailable", error=f"{type(exc).__name__}: {exc}")
        return record

    from dqverify.numeric.tiers import mp_tier
    if kind in ("exact", "mp"):
        A, B, C = _exact_inputs(n, seed)
        wA, wB, wC = _exact_inputs(1, WARMUP_SEED)
        if kind == "mp":
            tier = mp_tier(spec.get("dps", MP_DPS))
            A, B, C, wA, wB, wC = (M.to_tier(tier) for M in (A, B, C, wA, wB, wC))
            record["dps"] = tier.dps
    else:
        A, B, C = _float_inputs(n, seed)
        wA, wB, wC = _float_inputs(2, WARMUP_SEED)
    record["input_digest"] = _digest(A, B, C)

    # warm-up (untimed): lazy imports, BLAS threads, first-call caches
    if kind == "floor":
        _ = wA @ wB
    else:
        solve(wA, wB, wC)

    record["baseline_rss_mib"] = _rss_mib()
    record["peak_reset"] = _reset_peak()
    times, loops = [], 1
    result = None
    try:
        if kind == "floor":
            t0 = time.perf_counter()
            _ = A @ B
            first = time.perf_counter() - t0
            loops = max(1, min(100000, math.ceil(FLOOR_MIN_SAMPLE_SECONDS / max(first, 1e-9))))
            for _r in range(repeats):
                t0 = time.perf_counter()
                for _l in range(loops):
                    _ = A @ B
                times.append((time.perf_counter() - t0) / loops)
            record["loops_per_sample"] = loops
        else:
            for r in range(repeats):
                t0 = time.perf_counter()
                result = solve(A, B, C)
                times.append(time.perf_counter() - t0)
                if repeats > 1 and times[-1] > 2:
                    log(f"      repeat {r + 1}/{repeats}: {times[-1]:.3g} s")
    except Exception as exc:                                       # reported, not raised
        record.update(status="error", error=f"{type(exc).__name__}: {exc}",
                      traceback=traceback.format_exc(limit=8))
    record["peak_rss_mib"] = _peak_mib()
    record["times"] = times
    if times:
        record["median"] = statistics.median(times)
        record["min"], record["max"] = min(times), max(times)
    if record["baseline_rss_mib"] is not None:
        record["peak_minus_baseline_mib"] = record["peak_rss_mib"] - record["baseline_rss_mib"]
    if result is None:
        return record

    record["rel_residual"] = _rel_residual_float(A, B, C, result.X, result.Y)
    if kind == "exact":
        record["residual_squared"] = float(result.residual)     # the exact tier reports ||.||^2
    else:
        record["residual"] = _jsonable(result.residual)
    details = dict(getattr(result, "details", {}) or {})
    if kind == "structured":
        missing = [k for k in ("iterations", "history") if k not in details]
        if missing:
            record["details_missing"] = missing
        record["iterations"] = _jsonable(details.get("iterations"))
        history = details.get("history")
        record["history"] = _jsonable(list(history)) if history is not None else None
        record["final_history_residual"] = _jsonable(history[-1]) if history else None
    record["details"] = _jsonable({k: v for k, v in details.items() if k != "history"})
    save = spec.get("save")
    if save:
        if kind in ("dense", "structured"):
            np.savez(save, X=np.asarray(result.X.data, dtype=np.float64), Y=np.asarray(result.Y.data, dtype=np.float64))
        else:
            # exact as "p/q", mp as decimal strings: compared at high precision by the parent
            def text(M):
                return [str(v) for v in M.data.flat]
            with open(save, "w") as fh:
                json.dump({"X": text(result.X), "Y": text(result.Y)}, fh)
    return record


def run_solve_worker(spec: dict) -> dict:
    """Row 7, in-process: the solve of the command's own input file, timed as the command runs it
    (the file read exactly, rounded to float64, the solver ``--method auto`` picks)."""
    from pathlib import Path as _Path

    from dqverify.cli.solve import AUTO_STRUCTURED_FROM, _read_input, _solve
    from dqverify.numeric.tiers import FLOAT64

    problem, repeats = spec["problem"], spec["repeats"]
    record = {"kind": "solve", "problem": problem, "n": spec["n"], "seed": spec["seed"], "repeats": repeats,
              "pid": os.getpid(), "status": "ok"}
    try:
        A, B, C = (M.to_tier(FLOAT64) for M in _read_input(_Path(spec["input"]), problem))
        wA, wB, wC = (M.to_tier(FLOAT64) for M in _read_input(_Path(spec["warmup"]), problem))
        (m, n), (_, p) = A.shape, B.shape
        method = "structured" if 8 * n * (p + m) >= AUTO_STRUCTURED_FROM[problem]["float64"] else "dense"
        record["method"] = method
        _solve(problem, wA, wB, wC, "corrected", method)                 # warm-up, untimed
        record["baseline_rss_mib"] = _rss_mib()
        times = []
        for _r in range(repeats):
            t0 = time.perf_counter()
            solution = _solve(problem, A, B, C, "corrected", method)
            times.append(time.perf_counter() - t0)
        record["times"] = times
        record["median"] = statistics.median(times)
        record["iterations"] = (solution.details or {}).get("iterations")
        record["peak_rss_mib"] = _peak_mib()
    except Exception as exc:                                           # reported, not raised
        record.update(status="error", error=f"{type(exc).__name__}: {exc}", traceback=traceback.format_exc(limit=8),
                      times=[])
    return record


def worker_main(spec_text: str) -> int:
    spec = json.loads(spec_text)
    if spec["kind"] == "inputkind":                      # row 8 (issue #15), bench/axyb_kinds.py
        record = axyb_kinds.run_kind_worker(spec, {"_digest": _digest, "_rss_mib": _rss_mib, "_peak_mib": _peak_mib,
                                                   "_reset_peak": _reset_peak, "_jsonable": _jsonable,
                                                   "_rel_residual_float": _rel_residual_float})
    else:
        record = run_solve_worker(spec) if spec["kind"] == "solve" else run_worker(spec)
    with open(spec["result"], "w") as fh:
        json.dump(record, fh)
    return 0


# =================================================================================================
# parent: schedule, run, compare, report
# =================================================================================================

def run_job(spec: dict, workdir: Path, timeout: float, label: str, index: int, total: int,
            env: dict | None = None) -> dict:
    tag = f"{spec['kind']}-{spec.get('problem', 'axyb')}-{spec['n']}"
    spec = dict(spec, result=str(workdir / f"{tag}.json"))
    if spec["kind"] in ("dense", "structured"):
        spec["save"] = str(workdir / f"{tag}.npz")
    elif spec["kind"] in ("exact", "mp"):
        spec["save"] = str(workdir / f"{tag}-solution.json")
    log(f"[{index:2d}/{total}] {label} ({spec['repeats']} repeat{'s' * (spec['repeats'] != 1)}) ...")
    t0 = time.perf_counter()
    try:
        proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--worker", json.dumps(spec)],
                              cwd=ROOT, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, timeout=timeout,
                              env=env)
        code = proc.returncode
    except subprocess.TimeoutExpired:
        code = None
    wall = time.perf_counter() - t0
    path = Path(spec["result"])
    if code is None:
        record = {"kind": spec["kind"], "n": spec["n"], "seed": spec["seed"], "repeats": spec["repeats"],
                  "status": "timeout", "error": f"worker exceeded the {timeout:g} s budget", "times": []}
    elif code != 0 or not path.exists():
        record = {"kind": spec["kind"], "n": spec["n"], "seed": spec["seed"], "repeats": spec["repeats"],
                  "status": "error", "error": f"worker exited with code {code} and no result "
                                              f"(killed, e.g. out of memory?)", "times": []}
    else:
        record = json.loads(path.read_text())
    record["worker_wall_seconds"] = wall
    record["_save"] = spec.get("save")
    if record["status"] == "ok":
        peak = record.get("peak_rss_mib")
        log(f"        done: median {fmt_time(record.get('median'))}, peak {fmt_num(peak, 4)} MiB "
            f"(baseline {fmt_num(record.get('baseline_rss_mib'), 4)}), {wall:.1f} s")
    else:
        log(f"        {record['status'].upper()}: {record.get('error')} ({wall:.1f} s)")
    return record


def dqverify_command() -> list[str]:
    for candidate in (ROOT / ".venv" / "bin" / "dqverify", Path(sys.executable).parent / "dqverify"):
        if candidate.exists():
            return [str(candidate)]
    found = shutil.which("dqverify")
    if found:
        return [found]
    return [sys.executable, "-c", "import sys; from dqverify.cli.main import main; sys.exit(main())"]


def time_check(quick: bool, repeats: int, workdir: Path, timeout: float, index: int, total: int) -> dict:
    base = dqverify_command() + ["check"] + (["--quick"] if quick else [])
    label = "dqverify check" + (" --quick" if quick else "")
    record = {"command": " ".join(base) + " --json FILE",
              "json_supported": True, "times": [], "exit_codes": [], "claims": None, "status": "ok"}
    log(f"[{index:2d}/{total}] {label} ({repeats} repeat{'s' * (repeats != 1)}) ...")
    for r in range(repeats):
        out = workdir / f"check-{'quick' if quick else 'full'}-{r}.json"
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(base + ["--json", str(out)], cwd=ROOT, stdin=subprocess.DEVNULL,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=timeout)
            code = proc.returncode
        except subprocess.TimeoutExpired:
            record.update(status="timeout", error=f"exceeded the {timeout:g} s budget")
            log(f"        TIMEOUT after {timeout:g} s")
            break
        seconds = time.perf_counter() - t0
        record["times"].append(seconds)
        record["exit_codes"].append(code)
        if code not in (0, 1):
            record.update(status="error", error=f"exit code {code}")
        if out.exists():
            try:
                doc = json.loads(out.read_text())
                summary = doc.get("summary", {})
                record["claims"] = summary.get("claims")
                record["counts"] = summary.get("counts")
                record["unexpected"] = summary.get("unexpected")
                record["reported_total_seconds"] = doc.get("timing", {}).get("total_seconds")
            except (OSError, ValueError):
                pass
        log(f"        done: {seconds:.1f} s, exit code {code}, {record['claims']} claims")
    if record["times"]:
        record["median"] = statistics.median(record["times"])
    elif record["status"] == "ok":
        record["status"] = "error"
    return record


# --- row 7: the whole `dqverify solve` command ----------------------------------------------------

def write_problem(path: Path, n: int, seed: int, problem: str) -> Path:
    """The float inputs of rows 1/2 (A, B, C of ``default_rng(seed)``) as a problem JSON, each
    component written as its shortest round-trip decimal (``repr``, up to 17 digits): what a user's
    file of float64 numbers holds.  The float64 tier reads back the same doubles."""
    rng = np.random.default_rng(seed)
    matrices = {}
    for name in "ABC":
        data = rng.standard_normal((8, n, n))
        matrices[name] = [[[repr(float(data[c, i, j])) for c in range(8)] for j in range(n)] for i in range(n)]
    path.write_text(json.dumps({"schema": "dqverify.problem/1", "problem": problem, "matrices": matrices}))
    return path


def time_command(argv: list[str], repeats: int, timeout: float, output: Path | None = None) -> dict:
    """Wall time of ``dqverify solve ...`` (one fresh process per repeat), and the agreement field."""
    command = dqverify_command() + ["solve"] + argv + (["--output", str(output)] if output else [])
    record = {"command": " ".join(command), "times": [], "exit_codes": [], "status": "ok"}
    for _r in range(repeats):
        t0 = time.perf_counter()
        try:
            proc = subprocess.run(command, cwd=ROOT, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.PIPE, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            record.update(status="timeout", error=f"exceeded the {timeout:g} s budget")
            break
        record["times"].append(time.perf_counter() - t0)
        record["exit_codes"].append(proc.returncode)
        if proc.returncode != 0:
            record.update(status="error", error=f"exit code {proc.returncode}: {proc.stderr.strip()[-300:]}")
            break
    if record["times"] and record["status"] == "ok":
        record["median"] = statistics.median(record["times"])
    if output is not None and output.exists() and record["status"] == "ok":
        try:
            agreement = json.loads(output.read_text()).get("agreement", {})
            record["agreement"] = {k: v for k, v in agreement.items() if k != "reference_method"}
        except (OSError, ValueError):
            pass
    return record


def run_commands(rows, repeats: int, startup_repeats: int, workdir: Path, timeout: float, first: int,
                 total: int) -> dict:
    """Row 7: start-up once, then per (problem, n) the in-process solve and the whole command."""
    out = {"rows": []}
    tiny = write_problem(workdir / "startup.json", 1, WARMUP_SEED, "axyb")
    log(f"[{first:2d}/{total}] start-up: dqverify solve on a 1 x 1 problem, --reference none "
        f"({startup_repeats} repeats) ...")
    out["startup"] = time_command(["axyb", "--input", str(tiny), "--tier", "float64", "--reference", "none"],
                                  startup_repeats, timeout, workdir / "startup-out.json")
    log(f"        done: median {fmt_time(out['startup'].get('median'))}")
    for k, (problem, n) in enumerate(rows, first + 1):
        path = write_problem(workdir / f"command-{problem}-{n}.json", n, float_seed(n), problem)
        warm = write_problem(workdir / f"command-{problem}-warmup.json", 2, WARMUP_SEED, problem)
        spec = {"kind": "solve", "problem": problem, "n": n, "seed": float_seed(n), "repeats": repeats,
                "input": str(path), "warmup": str(warm)}
        solve = run_job(spec, workdir, timeout, f"in-process solve {problem} n={n}", k, total)
        log(f"        whole command: dqverify solve {problem} --tier float64 ({repeats} repeats) ...")
        command = time_command([problem, "--input", str(path), "--tier", "float64"], repeats, timeout,
                               workdir / f"command-{problem}-{n}-out.json")
        log(f"        done: median {fmt_time(command.get('median'))}, agreement {command.get('agreement')}")
        startup, solved, whole = median_of(out["startup"]), median_of(solve), median_of(command)
        budget = None if startup is None or solved is None else COMMAND_RATIO_MAX * (solved + startup)
        out["rows"].append({"problem": problem, "n": n, "seed": float_seed(n), "solve": solve, "command": command,
                            "solve_median": solved, "startup_median": startup, "command_median": whole,
                            "allowed_seconds": budget,
                            "command_over_solve_and_startup": ratio(whole, None if budget is None
                                                                    else budget / COMMAND_RATIO_MAX)})
    return out


# --- comparisons -------------------------------------------------------------------------------

def rel_difference(dense: dict, structured: dict) -> float | None:
    if dense.get("status") != "ok" or structured.get("status") != "ok":
        return None
    if dense.get("input_digest") != structured.get("input_digest"):
        raise RuntimeError(f"dense and structured saw different inputs at n = {dense['n']}")
    d, s = np.load(dense["_save"]), np.load(structured["_save"])
    num = math.sqrt(np.sum((s["X"] - d["X"]) ** 2) + np.sum((s["Y"] - d["Y"]) ** 2))
    den = math.sqrt(np.sum(d["X"] ** 2) + np.sum(d["Y"] ** 2))
    return float(num / den) if den > 0 else float(num)


def mp_exact_difference(exact: dict, mp: dict) -> float | None:
    """max |mp - exact| over every real component of X and Y, evaluated at 80 digits."""
    if exact.get("status") != "ok" or mp.get("status") != "ok":
        return None
    if exact.get("input_digest") != mp.get("input_digest"):
        raise RuntimeError(f"exact and mp saw different inputs at n = {exact['n']}")
    import mpmath
    ctx = mpmath.MPContext()
    ctx.dps = 80
    e = json.loads(Path(exact["_save"]).read_text())
    m = json.loads(Path(mp["_save"]).read_text())
    worst = ctx.mpf(0)
    for key in ("X", "Y"):
        for a, b in zip(e[key], m[key]):
            num, _, den = a.partition("/")
            exact_value = ctx.mpf(int(num)) / int(den or 1)
            worst = max(worst, abs(exact_value - ctx.mpf(b)))
    return float(worst)


def ratio(a, b):
    if a is None or b is None or not b:
        return None
    return a / b


def median_of(record: dict | None):
    return record.get("median") if record and record.get("status") == "ok" else None


# --- targets ------------------------------------------------------------------------------------

def evaluate_targets(meas: dict, comparisons: dict, checks: dict, planned: dict, commands: dict | None = None) -> list[dict]:
    def get(kind, n):
        return meas.get((kind, n))

    why = "--skip-check" if planned.get("skip_check") else "--quick"

    def missing(record, planned_flag, what):
        if not planned_flag:
            return "SKIPPED", f"not measured ({'--quick' if what != 'check' else why})"
        if record is None:
            return "FAIL", f"{what}: no measurement"
        return "FAIL", f"{what}: {record.get('status')} (see measurements)"

    rows = []
    for tid, label, target in TARGETS:
        verdict, measured, value = None, None, {}
        if tid == "speedup16":
            d, s = get("dense", 16), get("structured", 16)
            comp = comparisons["dense_vs_structured"].get(16, {})
            if median_of(d) is None or median_of(s) is None:
                bad = d if median_of(d) is None else s
                verdict, measured = missing(bad, planned["n16"], "dense" if bad is d else "structured")
            else:
                speed, diff = comp.get("dense_over_structured"), comp.get("rel_difference")
                value = {"speedup": speed, "rel_difference": diff}
                ok = speed is not None and speed >= SPEEDUP_MIN and diff is not None and diff <= REL_DIFF_MAX
                verdict = "PASS" if ok else "FAIL"
                measured = f"{fmt_num(speed, 3)}x, rel. diff {fmt_num(diff, 2)}"
        elif tid in ("structured128", "structured256"):
            n = 128 if tid == "structured128" else 256
            s = get("structured", n)
            if median_of(s) is None:
                verdict, measured = missing(s, planned[f"n{n}"], "structured")
            else:
                t = median_of(s)
                value = {"median_seconds": t, "peak_rss_mib": s.get("peak_rss_mib")}
                if n == 128:
                    ok = t <= STRUCTURED_128_MAX_S
                    measured = fmt_time(t)
                else:
                    peak = s.get("peak_rss_mib")
                    ok = t <= STRUCTURED_256_MAX_S and peak is not None and peak <= STRUCTURED_256_MAX_PEAK_MIB
                    measured = f"{fmt_time(t)}, peak {fmt_num(peak, 4)} MiB"
                verdict = "PASS" if ok else "FAIL"
        elif tid == "floor128":
            s, f = get("structured", 128), get("floor", 128)
            if median_of(s) is None or median_of(f) is None:
                bad = s if median_of(s) is None else f
                verdict, measured = missing(bad, planned["n128"], "structured" if bad is s else "floor")
            else:
                r = median_of(s) / median_of(f)
                value = {"ratio": r}
                verdict = "PASS" if r <= FLOOR_RATIO_128_MAX else "FAIL"
                measured = f"{fmt_num(r, 4)}"
        elif tid == "exact8":
            e = get("exact", 8)
            if median_of(e) is None:
                verdict, measured = missing(e, planned["exact8"], "exact")
            else:
                value = {"median_seconds": median_of(e)}
                verdict = "PASS" if median_of(e) <= EXACT_8_MAX_S else "FAIL"
                measured = fmt_time(median_of(e))
        elif tid in ("check_full", "check_quick"):
            rec = checks.get("full" if tid == "check_full" else "quick")
            limit = CHECK_FULL_MAX_S if tid == "check_full" else CHECK_QUICK_MAX_S
            if rec is None or rec.get("median") is None:
                verdict, measured = missing(rec, planned["check"], "check")
            else:
                value = {"median_seconds": rec["median"], "exit_codes": rec["exit_codes"]}
                verdict = "PASS" if rec["median"] <= limit and rec.get("status") == "ok" else "FAIL"
                measured = f"{fmt_time(rec['median'])} (exit {','.join(map(str, rec['exit_codes']))})"
        elif tid in COMMAND_TARGETS:
            want = COMMAND_TARGETS[tid]
            row = next((r for r in (commands or {}).get("rows", []) if (r["problem"], r["n"]) == want), None)
            if want not in planned.get("commands", ()):
                verdict, measured = "SKIPPED", "not measured (--quick)"
            elif row is None or row["command_median"] is None or row["allowed_seconds"] is None:
                bad = None if row is None else next(
                    (rec for rec in (row["command"], row["solve"], (commands or {}).get("startup"))
                     if median_of(rec) is None), None)
                verdict, measured = "FAIL", f"{'no measurement' if bad is None else bad.get('status')}: " \
                                            f"{(bad or {}).get('error', '')}"[:120]
            else:
                value = {"command_seconds": row["command_median"], "solve_seconds": row["solve_median"],
                         "startup_seconds": row["startup_median"], "allowed_seconds": row["allowed_seconds"],
                         "ratio": row["command_over_solve_and_startup"]}
                verdict = "PASS" if row["command_median"] <= row["allowed_seconds"] else "FAIL"
                measured = (f"{fmt_time(row['command_median'])} vs 3 x ({fmt_time(row['solve_median'])} + "
                            f"{fmt_time(row['startup_median'])}) = {fmt_time(row['allowed_seconds'])}")
        rows.append({"id": tid, "label": label, "target": target, "measured": measured,
                     "verdict": verdict, "value": value})
    return rows


# --- formatting ---------------------------------------------------------------------------------

def fmt_time(seconds) -> str:
    if seconds is None:
        return "-"
    if seconds >= 1:
        return f"{seconds:.3g} s"
    if seconds >= 1e-3:
        return f"{seconds * 1e3:.3g} ms"
    return f"{seconds * 1e6:.3g} us"


def fmt_num(value, digits=3) -> str:
    if value is None:
        return "-"
    if isinstance(value, float) and not math.isfinite(value):
        return "nan"
    return f"{value:.{digits}g}"


def cell(record: dict | None) -> str:
    if record is None:
        return "-"
    if record.get("status") == "ok":
        return fmt_time(record.get("median"))
    return record.get("status", "?")


def print_report(doc: dict, meas: dict) -> None:
    m = doc["machine"]
    print(f"AX - YB = C benchmark, {doc['generated']}: {m['cpu_count']} CPUs, {m['platform']}, "
          f"python {m['python']}, numpy {m['numpy']}" + ("  [--quick]" if doc["options"]["quick"] else ""))
    comp = doc["comparisons"]

    print("\n1. dense vs structured, float64, m = n = p (median time; peak RSS - baseline in MiB)")
    print(f"{'n':>4}  {'dense':>10}  {'structured':>11}  {'dense/struct':>12}  {'rel. diff':>9}  "
          f"{'dense mem':>9}  {'struct mem':>10}  {'dense/floor':>11}  {'struct/floor':>12}")
    for row in comp["dense_vs_structured_rows"]:
        n = row["n"]
        d, s = meas.get(("dense", n)), meas.get(("structured", n))
        print(f"{n:>4}  {cell(d):>10}  {cell(s):>11}  {fmt_num(row['dense_over_structured']):>12}  "
              f"{fmt_num(row['rel_difference'], 2):>9}  {fmt_num((d or {}).get('peak_minus_baseline_mib'), 3):>9}  "
              f"{fmt_num((s or {}).get('peak_minus_baseline_mib'), 3):>10}  {fmt_num(row['dense_over_floor'], 4):>11}  "
              f"{fmt_num(row['structured_over_floor'], 4):>12}")

    print("\n2./3. structured alone, float64 (floor = one DQ product A @ B at that n)")
    print(f"{'n':>4}  {'structured':>11}  {'rep':>3}  {'iter':>5}  {'rel. resid.':>11}  {'floor':>9}  "
          f"{'solve/floor':>11}  {'peak MiB':>8}  {'baseline':>8}")
    for row in comp["structured_vs_floor_rows"]:
        n = row["n"]
        s = meas.get(("structured", n))
        if n in doc["sizes"]["dense_vs_structured"]:
            continue
        print(f"{n:>4}  {cell(s):>11}  {(s or {}).get('repeats', '-'):>3}  {fmt_num((s or {}).get('iterations'), 6):>5}  "
              f"{fmt_num((s or {}).get('rel_residual'), 2):>11}  {cell(meas.get(('floor', n))):>9}  "
              f"{fmt_num(row['structured_over_floor'], 4):>11}  {fmt_num((s or {}).get('peak_rss_mib'), 4):>8}  "
              f"{fmt_num((s or {}).get('baseline_rss_mib'), 4):>8}")

    print(f"\n4. exact (python-flint) vs dense mp(dps={MP_DPS}), integer entries in -{EXACT_BOUND}..{EXACT_BOUND}")
    print(f"{'n':>4}  {'exact':>10}  {'mp dense':>10}  {'mp/exact':>9}  {'max|mp-exact|':>13}  "
          f"{'exact mem':>9}  {'mp mem':>7}")
    for row in comp["exact_vs_mp_rows"]:
        n = row["n"]
        e, p = meas.get(("exact", n)), meas.get(("mp", n))
        print(f"{n:>4}  {cell(e):>10}  {cell(p):>10}  {fmt_num(row['mp_over_exact'], 4):>9}  "
              f"{fmt_num(row['max_abs_mp_minus_exact'], 2):>13}  "
              f"{fmt_num((e or {}).get('peak_minus_baseline_mib'), 3):>9}  "
              f"{fmt_num((p or {}).get('peak_minus_baseline_mib'), 3):>7}")

    unavailable = sorted({r.get("error") for r in meas.values() if r.get("status") == "unavailable"})
    for reason in unavailable:
        print(f"\n   structured solver unavailable: {reason}")
    for r in meas.values():
        if r.get("status") in ("error", "timeout"):
            print(f"\n   {r['kind']} n={r['n']}: {r['status']}: {r.get('error')}")
    missing = sorted({k for r in meas.values() for k in r.get("details_missing", [])})
    if missing:
        print(f"\n   structured solver details lack {missing} (expected 'iterations' and 'history')")

    print("\n6. dqverify check")
    for key in ("full", "quick"):
        rec = doc["check"].get(key)
        if rec is None:
            print(f"   {key:5s}: skipped")
        else:
            print(f"   {key:5s}: {fmt_time(rec.get('median'))}, exit {rec.get('exit_codes')}, "
                  f"{rec.get('claims')} claims ({rec['command']})")

    commands = doc.get("commands") or {}
    print("\n7. the whole `dqverify solve` command, float64, 17-digit inputs, default reference "
          "(start-up: 1 x 1 problem, --reference none)")
    if commands.get("rows"):
        print(f"   start-up {fmt_time(median_of(commands.get('startup')))}")
        print(f"{'problem':>15} {'n':>3}  {'solve':>9}  {'method':>10}  {'command':>9}  {'cmd/(solve+start)':>17}  "
              f"reference")
        for row in commands["rows"]:
            agreement = row["command"].get("agreement") or {}
            if agreement.get("reference"):
                ref = (f"{agreement['reference']}: {min(agreement['digits_X'], agreement['digits_Y']):.1f} digits"
                       + (f" (reference known to {agreement['reference_digits']:.1f})"
                          if "reference_digits" in agreement else ""))
            else:
                ref = (agreement.get("skipped") or agreement.get("note") or "-")[:60]
            print(f"{row['problem']:>15} {row['n']:>3}  {fmt_time(row['solve_median']):>9}  "
                  f"{row['solve'].get('method', '-'):>10}  {fmt_time(row['command_median']):>9}  "
                  f"{fmt_num(row['command_over_solve_and_startup'], 3):>17}  {ref}")
    else:
        print("   not run")

    kinds = doc.get("kinds") or {}
    if kinds.get("rows"):
        axyb_kinds.print_kinds(kinds["rows"], fmt_time, fmt_num)
        for r in kinds.get("measurements", []):
            if r.get("status") != "ok":
                print(f"   {r.get('input')} {r.get('solver')} n={r.get('n')}: {r.get('status')}: {r.get('error')}")

    print("\ntargets")
    w1 = max(len(t["label"]) for t in doc["targets"])
    w2 = max(len(t["target"]) for t in doc["targets"])
    w3 = max(max(len(t["measured"] or "") for t in doc["targets"]), len("measured"))
    print(f"| {'target':{w1}s} | {'required':{w2}s} | {'measured':{w3}s} | verdict |")
    print(f"|{'-' * (w1 + 2)}|{'-' * (w2 + 2)}|{'-' * (w3 + 2)}|---------|")
    for t in doc["targets"]:
        print(f"| {t['label']:{w1}s} | {t['target']:{w2}s} | {(t['measured'] or ''):{w3}s} | {t['verdict']:7s} |")
    if kinds.get("targets"):
        print("\ntargets of row 8 (issue #15)")
        _print_target_table(kinds["targets"])
    everything = doc["targets"] + list(kinds.get("targets") or [])
    counts = {v: sum(t["verdict"] == v for t in everything) for v in ("PASS", "FAIL", "SKIPPED")}
    print(f"{counts['PASS']} PASS, {counts['FAIL']} FAIL, {counts['SKIPPED']} SKIPPED; "
          f"medians over the repeats in results.json")


def _print_target_table(targets: list[dict]) -> None:
    w1 = max(len(t["label"]) for t in targets)
    w2 = max(len(t["target"]) for t in targets)
    w3 = max(max(len(t["measured"] or "") for t in targets), len("measured"))
    print(f"| {'target':{w1}s} | {'required':{w2}s} | {'measured':{w3}s} | verdict |")
    print(f"|{'-' * (w1 + 2)}|{'-' * (w2 + 2)}|{'-' * (w3 + 2)}|---------|")
    for t in targets:
        print(f"| {t['label']:{w1}s} | {t['target']:{w2}s} | {(t['measured'] or ''):{w3}s} | {t['verdict']:7s} |")


# --- plot ---------------------------------------------------------------------------------------

def plot(doc: dict, meas: dict) -> bytes:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(14, 7), gridspec_kw={"width_ratios": [3, 2]})
    series = (("dense", "dense float64 (solve_axyb)", "C0", "o-"),
              ("structured", "structured float64", "C1", "s-"),
              ("floor", "floor: one DQ product A @ B", "C7", "x--"),
              ("exact", "exact (python-flint)", "C2", "^-"),
              ("mp", f"dense mp(dps={MP_DPS})", "C4", "d-"))
    for kind, label, color, style in series:
        pts = sorted((n, r) for (k, n), r in meas.items() if k == kind and median_of(r) is not None)
        if not pts:
            continue
        ns = [n for n, _ in pts]
        med = [r["median"] for _, r in pts]
        lo = [r["median"] - r["min"] for _, r in pts]
        hi = [r["max"] - r["median"] for _, r in pts]
        ax.errorbar(ns, med, yerr=[lo, hi], fmt=style, color=color, label=label, capsize=3, ms=5)

    # targets: absolute time limits, and limits relative to a measured time
    marks = [(128, STRUCTURED_128_MAX_S, "structured n=128 <= 10 s"),
             (256, STRUCTURED_256_MAX_S, "structured n=256 <= 60 s"),
             (8, EXACT_8_MAX_S, "exact n=8 <= 2 s")]
    d16 = median_of(meas.get(("dense", 16)))
    if d16:
        marks.append((16, d16 / SPEEDUP_MIN, "structured n=16 <= dense/100"))
    f128 = median_of(meas.get(("floor", 128)))
    if f128:
        marks.append((128, f128 * FLOOR_RATIO_128_MAX, "structured n=128 <= 300 x floor"))
    for k, (n, seconds, text) in enumerate(marks):
        ax.plot([n], [seconds], marker="v", color="red", ms=10, ls="none",
                label="targets (upper limits)" if k == 0 else None)
        ax.annotate(text, (n, seconds), textcoords="offset points", xytext=(6, 6), fontsize=7, color="red")
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel("n  (m = n = p)")
    ax.set_ylabel("median time (s); bars: min..max over repeats")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=3)
    ax.set_title("time vs n")

    comp = doc["comparisons"]
    rows = [r for r in comp["dense_vs_structured_rows"] if r["dense_over_structured"]]
    if rows:
        ax2.plot([r["n"] for r in rows], [r["dense_over_structured"] for r in rows], "o-", color="C1",
                 label="dense / structured")
    rows = [r for r in comp["structured_vs_floor_rows"] if r["structured_over_floor"]]
    if rows:
        ax2.plot([r["n"] for r in rows], [r["structured_over_floor"] for r in rows], "s-", color="C3",
                 label="structured / floor")
    rows = [r for r in comp["exact_vs_mp_rows"] if r["mp_over_exact"]]
    if rows:
        ax2.plot([r["n"] for r in rows], [r["mp_over_exact"] for r in rows], "d-", color="C4", label="mp / exact")
    ax2.axhline(SPEEDUP_MIN, color="C1", ls=":", lw=1)
    ax2.plot([16], [SPEEDUP_MIN], marker="^", color="C1", ms=10, ls="none",
             label=f"target: dense / structured >= {SPEEDUP_MIN:g} at n = 16")
    ax2.axhline(FLOOR_RATIO_128_MAX, color="C3", ls=":", lw=1)
    ax2.plot([128], [FLOOR_RATIO_128_MAX], marker="v", color="C3", ms=10, ls="none",
             label=f"target: structured / floor <= {FLOOR_RATIO_128_MAX:g} at n = 128")
    ax2.set_xscale("log", base=2)
    ax2.set_yscale("log")
    ax2.set_xlabel("n")
    ax2.set_ylabel("ratio of median times")
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.11), ncol=2)
    ax2.set_title("ratios")
    m = doc["machine"]
    fig.suptitle(f"AX - YB = C solvers, {m['cpu_count']} CPUs, numpy {m['numpy']}, {doc['generated']}"
                 + ("  (--quick)" if doc["options"]["quick"] else ""), fontsize=10)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    return buffer.getvalue()


# --- main ---------------------------------------------------------------------------------------

def _loadavg():
    try:
        return [round(v, 2) for v in os.getloadavg()]
    except (AttributeError, OSError):
        return None


#: Sources whose version the timings belong to (sha256 prefix recorded in results.json).
SOURCES = ("numeric/axyb.py", "numeric/axyb_structured.py", "numeric/krylov.py", "numeric/qsvd.py",
           "numeric/matrices.py", "numeric/tiers.py", "bench/axyb.py")


def source_digests() -> dict:
    out = {}
    for rel in SOURCES:
        path = ROOT / rel
        out[rel] = hashlib.sha256(path.read_bytes()).hexdigest()[:16] if path.exists() else None
    return out


def machine_info() -> dict:
    import mpmath
    import scipy
    import flint
    info = {"platform": platform.platform(), "machine": platform.machine(), "processor": platform.processor(),
            "cpu_count": os.cpu_count(), "python": platform.python_version(), "numpy": np.__version__,
            "scipy": scipy.__version__, "mpmath": mpmath.__version__, "python_flint": flint.__version__,
            "thread_env": {k: os.environ[k] for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
                           if k in os.environ}}
    try:
        info["cpu_affinity"] = len(os.sched_getaffinity(0))
    except AttributeError:
        pass
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    info["cpu_model"] = line.split(":", 1)[1].strip()
                    break
        with open("/proc/meminfo") as fh:
            info["mem_total_mib"] = round(float(fh.readline().split()[1]) / 1024.0)
    except OSError:
        pass
    return info


def parse_args(argv):
    parser = argparse.ArgumentParser(
        prog="bench/axyb.py", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Benchmark the solvers of AX - YB = C against the project's targets.\n\n" + __doc__.split("\n\n", 1)[1]
        .split("Writes ``results.json``")[0],
        epilog="Writes DIR/results.json and DIR/axyb.png atomically.  Exit code 0 unless the script itself "
               "fails (or, with --strict, a target is FAIL).")
    parser.add_argument("--quick", action="store_true",
                        help="smoke test: dense/structured n in {4, 8}, structured n = 32, exact/mp n = 2, "
                             f"{QUICK_REPEATS} repeats (1 for the structured large size and mp), no check timings")
    parser.add_argument("--out", metavar="DIR", type=Path, default=HERE, help="output directory (default bench/)")
    parser.add_argument("--repeats", metavar="N", type=int, default=None,
                        help="repeats of every measurement, overriding the default schedule (dense/structured "
                             f"{DEFAULT_REPEATS['dense']}, floor samples {DEFAULT_REPEATS['floor']}, large "
                             f"structured {','.join(map(str, DEFAULT_BIG_REPEATS))}, exact "
                             f"{DEFAULT_EXACT_REPEATS}, mp {DEFAULT_MP_REPEATS}, check 1)")
    parser.add_argument("--big-repeats", metavar="LIST", default=None,
                        help=f"repeats of the structured solve at n = {','.join(map(str, BIG_SIZES))}, comma-separated "
                             f"(default {','.join(map(str, DEFAULT_BIG_REPEATS))}; wins over --repeats)")
    parser.add_argument("--strict", action="store_true", help="exit 1 when any target is FAIL")
    parser.add_argument("--skip-check", action="store_true", help="do not time dqverify check / check --quick")
    parser.add_argument("--skip-kinds", action="store_true", help="do not run row 8 (every input kind, issue #15)")
    parser.add_argument("--kinds-only", action="store_true",
                        help="run row 8 alone (the other rows and their targets show as SKIPPED)")
    parser.add_argument("--timeout", metavar="SECONDS", type=float, default=3600.0,
                        help="budget of one measurement (one child process, all its repeats; default 3600); "
                             "an overrun is recorded as timeout and its targets FAIL")
    parser.add_argument("--worker", metavar="JSON", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.repeats is not None and args.repeats < 1:
        parser.error("--repeats must be at least 1")
    return args, parser


def main(argv=None) -> int:
    args, parser = parse_args(sys.argv[1:] if argv is None else argv)
    if args.worker is not None:
        return worker_main(args.worker)
    from dqverify.cli.files import write_bytes_atomic, write_text_atomic

    # decide about the output directory and the options before minutes of measuring
    if args.out.exists() and not args.out.is_dir():
        parser.error(f"--out {args.out} exists and is not a directory")
    try:
        args.out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        parser.error(f"cannot create --out {args.out}: {error.strerror or error}")
    if args.big_repeats:
        try:
            values = [int(v) for v in args.big_repeats.split(",")]
        except ValueError:
            values = []
        if len(values) != len(BIG_SIZES) or min(values) < 1:
            parser.error(f"--big-repeats needs {len(BIG_SIZES)} positive counts (one per n in {BIG_SIZES})")

    started = time.perf_counter()
    load_start = _loadavg()
    sources = source_digests()
    if load_start and load_start[0] > 0.5:
        log(f"warning: load average {load_start[0]:.2f} at start; other processes will distort the timings")
    generated = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    quick = args.quick
    dense_sizes = QUICK_DENSE_SIZES if quick else DENSE_SIZES
    big_sizes = QUICK_BIG_SIZES if quick else BIG_SIZES
    exact_mp_sizes = QUICK_EXACT_MP_SIZES if quick else EXACT_MP_SIZES
    exact_only_sizes = QUICK_EXACT_ONLY_SIZES if quick else EXACT_ONLY_SIZES

    def reps(kind, n=None):
        if kind == "big":
            if args.big_repeats:
                values = [int(v) for v in args.big_repeats.split(",")]
                if len(values) != len(BIG_SIZES) or min(values) < 1:
                    parser.error(f"--big-repeats needs {len(BIG_SIZES)} positive counts (one per n in {BIG_SIZES})")
                return values[BIG_SIZES.index(n)]
            if args.repeats is not None:
                return args.repeats
            return 1 if quick else DEFAULT_BIG_REPEATS[BIG_SIZES.index(n)]
        if args.repeats is not None:
            return args.repeats
        if quick:
            return 1 if kind == "mp" else (DEFAULT_REPEATS["floor"] if kind == "floor" else QUICK_REPEATS)
        if kind == "exact":
            return DEFAULT_EXACT_REPEATS[n]
        if kind == "mp":
            return DEFAULT_MP_REPEATS[n]
        return DEFAULT_REPEATS[kind]

    if args.kinds_only:
        dense_sizes = big_sizes = exact_mp_sizes = exact_only_sizes = ()
    kind_job_list = [] if args.skip_kinds else axyb_kinds.kind_jobs(quick, WARMUP_SEED)

    jobs = []           # (spec, label)
    for n in dense_sizes:
        s = float_seed(n)
        jobs.append(({"kind": "floor", "n": n, "seed": s, "repeats": reps("floor")}, f"floor A @ B n={n}"))
        jobs.append(({"kind": "dense", "n": n, "seed": s, "repeats": reps("dense")}, f"dense float64 n={n}"))
        jobs.append(({"kind": "structured", "n": n, "seed": s, "repeats": reps("structured")},
                     f"structured float64 n={n}"))
    for n in big_sizes:
        s = float_seed(n)
        jobs.append(({"kind": "floor", "n": n, "seed": s, "repeats": reps("floor")}, f"floor A @ B n={n}"))
        jobs.append(({"kind": "structured", "n": n, "seed": s, "repeats": reps("big", n)}, f"structured float64 n={n}"))
    for n in exact_mp_sizes:
        s = exact_seed(n)
        jobs.append(({"kind": "exact", "n": n, "seed": s, "repeats": reps("exact", n)}, f"exact n={n}"))
        jobs.append(({"kind": "mp", "n": n, "seed": s, "repeats": reps("mp", n), "dps": MP_DPS},
                     f"mp(dps={MP_DPS}) dense n={n}"))
    for n in exact_only_sizes:
        jobs.append(({"kind": "exact", "n": n, "seed": exact_seed(n), "repeats": reps("exact", n)}, f"exact n={n}"))
    check_jobs = [] if (quick or args.skip_check or args.kinds_only) else ["quick", "full"]
    command_rows = () if args.kinds_only else (QUICK_COMMAND_ROWS if quick else COMMAND_ROWS)
    command_repeats = args.repeats or (1 if quick else DEFAULT_COMMAND_REPEATS)
    startup_repeats = args.repeats or (2 if quick else STARTUP_REPEATS)
    total = len(jobs) + len(check_jobs) + 1 + len(command_rows) + len(kind_job_list)

    meas, checks = {}, {}
    with tempfile.TemporaryDirectory(prefix="axyb-bench-") as tmp:
        workdir = Path(tmp)
        for k, (spec, label) in enumerate(jobs, 1):
            meas[(spec["kind"], spec["n"])] = run_job(spec, workdir, args.timeout, label, k, total)
        for k, key in enumerate(check_jobs, len(jobs) + 1):
            checks[key] = time_check(key == "quick", reps("check"), workdir, args.timeout, k, total)
        commands = run_commands(command_rows, command_repeats, startup_repeats, workdir, args.timeout,
                                len(jobs) + len(check_jobs) + 1, total)
        kind_records = {}
        # row 8 runs BLAS on one thread unless OPENBLAS_NUM_THREADS says otherwise (as bench/dqsys.py does):
        # on 2 cores shared with other work, OpenBLAS's second thread spins against the other processes
        kind_env = dict(os.environ)
        kind_env.setdefault("OPENBLAS_NUM_THREADS", "1")
        first = len(jobs) + len(check_jobs) + 1 + len(command_rows) + 1
        for k, (spec, label) in enumerate(kind_job_list, first):
            spec = dict(spec, save=str(workdir / f"inputkind-{spec['problem']}-{spec['n']}.npz"))
            kind_records[(spec["input"], spec["solver"], spec["n"])] = run_job(spec, workdir, args.timeout, label, k, total,
                                                                               env=kind_env)
        kind_table = axyb_kinds.kind_rows(kind_records)

        # comparisons (the saved solutions live in workdir)
        dvs, svf, evm = [], [], []
        for n in dense_sizes:
            d, s, f = meas.get(("dense", n)), meas.get(("structured", n)), meas.get(("floor", n))
            dvs.append({"n": n, "dense_median": median_of(d), "structured_median": median_of(s),
                        "floor_median": median_of(f),
                        "dense_over_structured": ratio(median_of(d), median_of(s)),
                        "rel_difference": rel_difference(d, s),
                        "dense_over_floor": ratio(median_of(d), median_of(f)),
                        "structured_over_floor": ratio(median_of(s), median_of(f))})
        for n in tuple(dense_sizes) + tuple(big_sizes):
            s, f = meas.get(("structured", n)), meas.get(("floor", n))
            svf.append({"n": n, "structured_median": median_of(s), "floor_median": median_of(f),
                        "structured_over_floor": ratio(median_of(s), median_of(f)),
                        "iterations": (s or {}).get("iterations"), "rel_residual": (s or {}).get("rel_residual")})
        for n in tuple(exact_mp_sizes) + tuple(exact_only_sizes):
            e, p = meas.get(("exact", n)), meas.get(("mp", n))
            evm.append({"n": n, "exact_median": median_of(e), "mp_median": median_of(p),
                        "mp_over_exact": ratio(median_of(p), median_of(e)),
                        "max_abs_mp_minus_exact": mp_exact_difference(e, p) if p else None})

    comparisons = {"dense_vs_structured_rows": dvs, "structured_vs_floor_rows": svf, "exact_vs_mp_rows": evm,
                   "dense_vs_structured": {r["n"]: r for r in dvs}}
    planned = {"n16": 16 in dense_sizes, "n128": 128 in big_sizes, "n256": 256 in big_sizes,
               "exact8": 8 in exact_only_sizes, "check": bool(check_jobs), "skip_check": args.skip_check,
               "commands": tuple(command_rows)}
    targets = evaluate_targets(meas, comparisons, checks, planned, commands)
    kind_target_rows = ([] if args.skip_kinds else
                        axyb_kinds.kind_targets(kind_table, quick, fmt_time, fmt_num))
    if args.kinds_only:
        for target in targets:
            if target["verdict"] == "SKIPPED":
                target["measured"] = "not measured (--kinds-only)"
    del comparisons["dense_vs_structured"]

    records = []
    for rec in meas.values():
        rec = {k: v for k, v in rec.items() if not k.startswith("_")}
        records.append(rec)
    seeds = {"float64": {str(n): float_seed(n) for n in tuple(dense_sizes) + tuple(big_sizes)},
             "exact_mp": {str(n): exact_seed(n) for n in tuple(exact_mp_sizes) + tuple(exact_only_sizes)},
             "warmup": WARMUP_SEED, "check": 0}
    doc = {
        "schema": SCHEMA,
        "generated": generated,
        "machine": machine_info(),
        "sources": sources,
        "options": {"quick": quick, "repeats": args.repeats, "big_repeats": args.big_repeats, "strict": args.strict,
                    "skip_check": args.skip_check, "timeout_seconds": args.timeout, "out": str(args.out)},
        "sizes": {"dense_vs_structured": list(dense_sizes), "structured_large": list(big_sizes),
                  "exact_vs_mp": list(exact_mp_sizes), "exact_only": list(exact_only_sizes),
                  "commands": [list(row) for row in command_rows]},
        "seeds": seeds,
        "inputs": {"float64": "A, B, C: DQMatrix(rng.standard_normal((8, n, n)), FLOAT64) in that order, "
                              "rng = np.random.default_rng(seed); floor: A @ B",
                   "exact_mp": f"A, B, C: DQMatrix.random_integer(n, n, rng, EXACT, bound={EXACT_BOUND}); "
                               f"mp: .to_tier(mp_tier({MP_DPS}))"},
        "repeats": {f"{r['kind']}-{r['n']}": r.get("repeats") for r in records},
        "median_definition": "statistics.median of the repeat times (mean of the two middle values for an even "
                             "count); floor times are per product, each sample looping the product "
                             f"until it takes >= {FLOOR_MIN_SAMPLE_SECONDS} s",
        "memory_definition": "per child process: baseline_rss_mib = VmRSS after imports, input construction "
                             "and an untimed warm-up solve; peak_rss_mib = VmHWM at the end (reset to the "
                             "baseline before the timed repeats when peak_reset is true); "
                             "peak_minus_baseline_mib = their difference",
        "measurements": records,
        "comparisons": comparisons,
        "check": checks,
        "commands": {"startup": {k: v for k, v in commands["startup"].items() if not k.startswith("_")},
                     "rows": [{**row, "solve": {k: v for k, v in row["solve"].items() if not k.startswith("_")}}
                              for row in commands["rows"]],
                     "definition": "command: wall time of `dqverify solve PROBLEM --input FILE --tier float64 "
                                   "--output OUT` (default reference), median of fresh processes; solve: the "
                                   "in-process solve of the same file as the command runs it (median, warm "
                                   "child); start-up: the command on a 1 x 1 problem with --reference none; "
                                   f"target: command <= {COMMAND_RATIO_MAX:g} x (solve + start-up)"},
        "targets": targets,
        "kinds": {"definition": axyb_kinds.__doc__.strip(), "skipped": args.skip_kinds,
                  "openblas_threads": os.environ.get("OPENBLAS_NUM_THREADS", "1"),
                  "seeds": {f"{spec['input']}-{spec['n']}": spec["seed"] for spec, _ in kind_job_list},
                  "hermitian_maxiter": {str(n): v for n, v in axyb_kinds.HERMITIAN_MAXITER.items()},
                  "measurements": [{k: v for k, v in rec.items() if not k.startswith("_")}
                                   for rec in kind_records.values()],
                  "rows": kind_table, "targets": kind_target_rows},
        "total_seconds": None,
    }
    doc["total_seconds"] = time.perf_counter() - started
    doc["machine"]["loadavg_start"], doc["machine"]["loadavg_end"] = load_start, _loadavg()
    print_report(doc, meas)
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    write_text_atomic(out / "results.json", json.dumps(_jsonable(doc), indent=1) + "\n")
    write_bytes_atomic(out / "axyb.png", plot(doc, meas))
    print(f"wrote {out / 'results.json'} and {out / 'axyb.png'} ({doc['total_seconds']:.0f} s)")
    if args.strict and any(t["verdict"] == "FAIL" for t in targets + kind_target_rows):
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
