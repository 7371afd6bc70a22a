"""``dqverify oracle export|verify|solve``: the reference-oracle corpus ``dqverify.vectors/1``.

* ``export DIR [--families F ...] [--seed N]`` writes one JSON file per vector (with the same data
  as ``.mat`` and ``.npz``) under ``DIR/vectors/``, the JSON Schema of a vector, a README and a
  ``MANIFEST.json`` with the SHA-256 of every file.  Everything is computed first, then all files
  are written to temporaries and renamed together; DIR must be empty, absent or an earlier
  dqverify corpus (otherwise exit 2).  Stale files of an earlier corpus are deleted only inside
  the corpus, by names dqverify writes, and only when unchanged (:func:`_stale_files`).
* ``verify DIR CANDIDATE`` grades another implementation's answers (a directory of ``<id>.json``
  or ``<id>.mat`` files, directly in CANDIDATE or in ``CANDIDATE/vectors/``) against each
  vector's tolerance: exit 0 when every vector passes, 1 when any fails, 2 on unreadable input.
* ``solve DIR OUT`` runs this project's float64 solvers on every vector and writes such a
  candidate directory.

Dispatched by :mod:`dqverify.cli.main` through :func:`add_parser` and :func:`run`.
"""
from __future__ import annotations

import argparse
import hashlib
import io
import json
import os
import re
import sys
from pathlib import Path
from typing import Any, Sequence, TextIO

import numpy as np

from dqverify.numeric.oracle import (
    COMPONENTS,
    DIGITS,
    DEFINITIONS,
    FAMILIES,
    FAMILY_DOCS,
    LARGE_SIZES,
    SCHEMA_ID,
    VECTOR_SCHEMA,
    _layout,
    _unlayout,
    build_family,
    decode_value,
    float64_answers,
    frac_str,
    grade_vector,
    reference_array,
    reference_fractions,
)
from dqverify.schemas import CANDIDATE_SCHEMA

from .errors import UsageError
from .files import (
    STDIN,
    check_output_dir,
    check_output_file,
    parse_json_text,
    read_input,
    read_json,
    refuse_overwrite,
    write_all_atomic,
)

__all__ = ["add_parser", "run", "export_corpus", "load_corpus", "solve_corpus", "select_vectors",
           "verify_candidate", "describe_grade", "corpus_readme", "SCHEMA_FILE", "CANDIDATE_SCHEMA"]

SCHEMA_FILE = "dqverify.vectors-1.schema.json"
EXIT_OK, EXIT_FAIL, EXIT_USAGE = 0, 1, 2
#: Seeds are 64-bit unsigned integers (numpy's SeedSequence takes non-negative integers).
MAX_SEED = 2 ** 64 - 1
#: The largest size ``--large`` accepts (the n = 64 vectors take about a minute and some 100 MB).
MAX_LARGE = 64


# --- files -------------------------------------------------------------------------------------------
def _dumps(document: Any) -> str:
    return json.dumps(document, indent=1, sort_keys=False) + "\n"


def _mat_bytes(vector: dict) -> bytes:
    import scipy.io


    variables: dict[str, Any] = {"id": vector["id"], "family": vector["family"], "operation": vector["operation"],
                                 "schema": vector["schema"]}
    for key in ("c", "cond", "cond_power", "unit_roundoff", "scale", "absolute"):
        variables[f"tolerance_{key}"] = float(vector["tolerance"][key])
    for group in ("inputs", "outputs"):
        for name, value in vector[group].items():
            variables[name] = np.asarray(reference_array(value), dtype=np.float64)
            variables[f"{name}_bound"] = float(value["bound"])
            if value["exact"] is not None:
                variables[f"{name}_exact"] = _cells(reference_fractions(value), str_of=_frac)
            variables[f"{name}_decimal"] = _cells(_canonical_decimals(value), str_of=str)
    buffer = io.BytesIO()
    scipy.io.savemat(buffer, variables, do_compression=True, oned_as="row")
    data = bytearray(buffer.getvalue())
    # the 116-byte text header carries the creation time: a fixed text keeps exports byte-reproducible
    data[:116] = _MAT_HEADER
    return bytes(data)


_MAT_HEADER = b"MATLAB 5.0 MAT-file, written by dqverify oracle export (dqverify.vectors/1)".ljust(116, b" ")


def _frac(f) -> str:

    return frac_str(f)


def _canonical_decimals(value: dict) -> np.ndarray:

    return _unlayout(value["type"], np.asarray(value["decimal"], dtype=object))


def _cells(array: np.ndarray, str_of) -> np.ndarray:
    out = np.empty(np.shape(array), dtype=object)
    for index, v in np.ndenumerate(np.asarray(array, dtype=object)):
        out[index] = str_of(v)
    return out


def _npz_bytes(vector: dict) -> bytes:

    arrays: dict[str, np.ndarray] = {}
    for group in ("inputs", "outputs"):
        for name, value in vector[group].items():
            arrays[name] = np.asarray(reference_array(value), dtype=np.float64)
            arrays[f"{name}_bound"] = np.asarray(float(value["bound"]))
            if value["exact"] is not None:
                arrays[f"{name}_exact"] = np.asarray(_cells(reference_fractions(value), _frac).astype(str))
            arrays[f"{name}_decimal"] = np.asarray(_cells(_canonical_decimals(value), str).astype(str))
    arrays["tolerance_absolute"] = np.asarray(float(vector["tolerance"]["absolute"]))
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


# --- export -------------------------------------------------------------------------------------------
def _existing_corpus(directory: Path) -> dict | None:
    """None for an absent or empty directory, the old manifest for a dqverify corpus; else UsageError."""
    if not directory.exists():
        return None
    if not directory.is_dir():
        raise UsageError(f"{directory} exists and is not a directory")
    entries = [p for p in directory.iterdir()]
    if not entries or (len(entries) == 1 and entries[0].name == "vectors" and entries[0].is_dir()
                       and not entries[0].is_symlink() and not any(entries[0].iterdir())):
        return None                    # empty, or what an export interrupted before its first file leaves
    manifest = directory / "MANIFEST.json"
    try:
        document = read_json(manifest, "manifest")
        schema = document.get("schema", "") if isinstance(document, dict) else ""
    except UsageError:
        document, schema = None, ""
    if not (isinstance(schema, str) and schema.startswith("dqverify.vectors/")):
        raise UsageError(f"{directory} is not empty and holds no dqverify.vectors corpus (no dqverify MANIFEST.json); "
                         "refusing to write into it")
    return document


_STALE_NAME = re.compile(r"vectors/[a-z0-9][a-z0-9-]*\.(?:json|mat|npz)")


def _inside(path: Path, root: Path) -> bool:
    """``path`` (symlinks resolved) lies inside ``root`` (resolved)."""
    real, base = Path(os.path.realpath(path)), Path(os.path.realpath(root))
    return real != base and base in real.parents


def _stale_files(directory: Path, old: dict | None, written: Sequence[str]) -> list[Path]:
    """Files of the older corpus to delete: only names dqverify itself writes (``vectors/<id>.json|mat|npz``,
    the schema, the README), relative, inside the corpus after resolving symlinks, not symlinks
    themselves, and whose content still has the SHA-256 the old manifest lists (a file someone
    changed or put there is theirs, and stays)."""
    if not old or not isinstance(old.get("files"), list):
        return []
    stale = []
    for entry in old["files"]:
        name = entry.get("path") if isinstance(entry, dict) else None
        digest = entry.get("sha256") if isinstance(entry, dict) else None
        if not isinstance(name, str) or not isinstance(digest, str) or name in written:
            continue
        if not (_STALE_NAME.fullmatch(name) or name in (SCHEMA_FILE, "README.md")):
            continue
        path = directory / name
        try:
            if path.is_symlink() or not path.is_file() or not _inside(path, directory):
                continue
            if _sha256(path) != digest:
                continue
        except OSError:
            continue
        stale.append(path)
    return stale


def export_corpus(directory: Path, families: Sequence[str] | None = None, seed: int = 0,
                  large: Sequence[int] = ()) -> dict:
    """Write the corpus to ``directory``; return the manifest.

    Everything is computed first; then every file is written to a temporary and all are renamed
    together, so a failure or Ctrl-C leaves an existing corpus as it was (or a new directory with
    no corpus files).  Stale files of an older corpus are deleted only as :func:`_stale_files` allows."""

    directory = Path(directory)
    families = list(dict.fromkeys(families or FAMILIES))
    unknown = [f for f in families if f not in FAMILIES]
    if unknown:
        raise UsageError(f"unknown famil{'y' if len(unknown) == 1 else 'ies'} {', '.join(unknown)}; "
                         f"choose from {', '.join(FAMILIES)}")
    if not 0 <= int(seed) <= MAX_SEED:
        raise UsageError(f"--seed must be a whole number from 0 to 2**64 - 1; got {seed}")
    old = _existing_corpus(directory)
    check_output_dir(directory)
    vectors_dir = directory / "vectors"
    if vectors_dir.is_symlink() or (vectors_dir.exists() and not _inside(vectors_dir, directory)):
        raise UsageError(f"{vectors_dir} is a symbolic link; refusing to write through it")
    large = tuple(int(n) for n in large)
    if any(not 3 <= n <= MAX_LARGE for n in large):
        raise UsageError(f"--large sizes must lie in 3 .. {MAX_LARGE}; got {', '.join(map(str, large))}")
    vectors = [v for family in families for v in build_family(family, seed, large)]
    contents: dict[str, bytes] = {}
    for vector in vectors:
        base = f"vectors/{vector['id']}"
        contents[f"{base}.json"] = _dumps(vector).encode("utf-8")
        contents[f"{base}.mat"] = _mat_bytes(vector)
        contents[f"{base}.npz"] = _npz_bytes(vector)
    contents[SCHEMA_FILE] = (json.dumps(VECTOR_SCHEMA, indent=1) + "\n").encode("utf-8")
    contents["README.md"] = corpus_readme(vectors, seed).encode("utf-8")
    written = list(contents)
    manifest = {"schema": SCHEMA_ID, "kind": "manifest", "generator": "dqverify oracle export", "seed": int(seed),
                "families": families, "large": list(large), "vectors": [v["id"] for v in vectors],
                "files": [{"path": name, "sha256": hashlib.sha256(data).hexdigest()} for name, data in contents.items()]}
    stale = _stale_files(directory, old, written)
    contents["MANIFEST.json"] = _dumps(manifest).encode("utf-8")
    try:
        vectors_dir.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"cannot create {vectors_dir}: {error.strerror}") from None
    write_all_atomic({directory / name: data for name, data in contents.items()})
    for path in stale:                                       # drop stale files of the older corpus
        try:
            path.unlink()
        except OSError:
            pass
    return manifest


def _example_value(name: str, value: dict, limit: int = 12) -> str:
    """One value of a worked example: the exact rationals (or decimals), a row per line."""
    text = value["exact"] if value["exact"] is not None else value["decimal"]
    where = "exact" if value["exact"] is not None else f"decimal, bound {value['bound']:.2g}"
    head = f"{name}  ({value['type']}, shape {value['shape']}, {where})"
    if not value["shape"]:
        return f"{head}:\n    {text}"
    rows = text if isinstance(text, list) else [text]
    lines = [f"    {json.dumps(row, separators=(',', ':'))}" for row in rows[:limit]]
    if len(rows) > limit:
        lines.append(f"    ... ({len(rows) - limit} more rows in the file)")
    return f"{head}:\n" + "\n".join(lines)


def _family_section(family: str, members: list[dict]) -> str:
    doc = FAMILY_DOCS[family]
    rows = "\n".join(f"| `{name}` | {kind} | {meaning} |" for name, (kind, meaning) in doc["outputs"].items())
    example = min(members, key=lambda v: (sum(len(json.dumps(x["exact"] if x["exact"] is not None else x["decimal"]))
                                               for x in v["outputs"].values()), v["id"]))
    tol = example["tolerance"]
    shown = "\n".join(_example_value(k, v) for k, v in example["inputs"].items())
    answers = "\n".join(_example_value(k, v) for k, v in example["outputs"].items())
    details = f"\ndetails: {json.dumps(example['details'], separators=(', ', ': '))}" if example.get("details") else ""
    return f"""### `{family}` ({len(members)} vectors: {', '.join(v['member'] for v in members)})

{doc['problem']}

| output | kind | meaning |
|---|---|---|
{rows}

Worked example, `vectors/{example['id']}.json` ({example['description']}). Inputs:

{shown}

Expected outputs:

{answers}
{details}

Tolerance: `c = {tol['c']:g}`, `cond = {tol['cond']:.6g}`, `cond_power = {tol['cond_power']}`,
`scale = {tol['scale']:.6g}`, so `absolute = {tol['absolute']:.3g}` (plus each output's `bound`);
{tol.get('note', '')}.
"""


def corpus_readme(vectors: list[dict], seed: int) -> str:
    """The README of an exported corpus: enough to write a passing implementation from it alone."""
    counts: dict[str, list[dict]] = {}
    for v in vectors:
        counts.setdefault(v["family"], []).append(v)
    table = "\n".join(f"| `{f}` | {len(n)} |" for f, n in counts.items())
    sections = "\n".join(_family_section(f, members) for f, members in counts.items())
    return f"""# dqverify reference vectors (`dqverify.vectors/1`)

Generated by `dqverify oracle export` with seed {seed}. Every file is listed with its SHA-256 in
`MANIFEST.json`. `{SCHEMA_FILE}` is the JSON Schema (draft 2020-12) of one vector file.

| family | vectors |
|---|---|
{table}

## Definitions

{DEFINITIONS}
## One vector: `vectors/<id>.json` (same data in `<id>.mat` and `<id>.npz`)

- `inputs` and `outputs` map names to values. A value has `type` (`dq`, `q`, `real` or `int`),
  `shape`, `exact`, `decimal` and `bound`.
- `dq` and `q` values are lists of rows; each entry is a list of the 8 (or 4) components in the
  order {COMPONENTS} (a quaternion uses the first four). `shape` is `[m, n]` (rows, columns);
  `real` values are plain nested lists of that `shape`; `int` values are one integer.
- `exact` holds exact rationals as strings `"p/q"` (or `"p"` for integers). Every input is exact.
  An output has `exact: null` when it is irrational (a norm: a square root) or when its exact
  denominators would run to thousands of digits (the larger axyb vectors); `decimal` is then the
  midpoint of a certified enclosure.
- `decimal` holds the value correctly rounded to {DIGITS} significant digits (half-even).
- `bound` is a certified upper bound on `|decimal - true value|` over the entries: the decimal
  rounding for exact values, and the ball radius plus the rounding for values enclosed with ball
  arithmetic (python-flint arb, 200 bits). Decimal inputs of the hand-eye family are exact (bound 0).
- `tolerance` is what a float64 implementation must reach:
  `tolerance = c * cond**cond_power * unit_roundoff * scale + bound`, with `unit_roundoff = 2**-52`
  and the error `max |candidate - reference|` over every entry and component of an output. `cond` is
  `sigma_max / sigma_min_nonzero` of the real system matrix (exact rank, singular values in mpmath at
  30 digits); `note` says which matrix. For `dq-exp-log`, which has no system matrix, `cond` is the
  2-norm of the Jacobian of the 8 -> 8 real map at the input (at least 1), and its reference answers are
  enclosed by ball arithmetic from the closed forms (no exact value: `exact` is null). `absolute` is the first term, precomputed. `c` grows with
  the size for the larger vectors (`c = 64 n`: what float64 can be expected to reach). Integer
  outputs (ranks) must be equal.
- `details` holds facts about the vector that are not graded (`consistent`, ranks, and for
  inconsistent axyb vectors `residual_FR_squared`, the exact square of `residual_FR`).

In `.mat` and `.npz`, a value `N` is a float64 array: shape (8, m, n) or (4, m, n) for dual
quaternion and quaternion matrices (component first), the plain shape for real values. `N_exact` and
`N_decimal` hold the strings (MATLAB cell arrays in `.mat`) in the same shape, and `N_bound` the bound.

## The families

{sections}
## Grading another implementation

Write a directory with one `<id>.json` per vector, `{{"outputs": {{"X": [[[...8 numbers...], ...], ...]}}}}`
(the JSON layout above, every output of the vector by its name; numbers or numeric strings), or one
`<id>.mat` per vector with variables named like the outputs in the (8, m, n) layout, then run

    dqverify oracle verify DIR CANDIDATE     # exit 0 all pass, 1 some fail, 2 unreadable input
    dqverify oracle verify DIR CANDIDATE --families axyb,axyb-hermitian --vectors dqsys-system-01
    dqverify oracle solve DIR OUT            # dqverify's own float64 answers, as a candidate

MATLAB and Octave users: `examples/octave/` in the dqverify repository has a grader
(`dqverify_grade.m`) that loads these `.mat` files, calls your function on each vector and grades it
exactly like `oracle verify`, and a brute-force AX - YB = C solver written from this README alone.

## Reading a vector

MATLAB:

    v = load('vectors/axyb-rankdef-01.mat');
    [~, m, n] = size(v.X_exact);          % MATLAB drops a trailing singleton dimension of v.X
    X_st1 = reshape(v.X(1,:), m, n);      % the st.1 component of X (m x n); not squeeze (m = 1)
    X_exact = v.X_exact;                  % cell array of 'p/q' strings, same shape

Python:

    import json
    from fractions import Fraction
    v = json.load(open("vectors/axyb-rankdef-01.json"))
    X = [[[Fraction(c) for c in entry] for entry in row] for row in v["outputs"]["X"]["exact"]]
"""


# --- loading ------------------------------------------------------------------------------------------
def load_corpus(directory: Path, check_hashes: bool = True) -> tuple[dict, list[dict]]:
    """The manifest and the vectors of a corpus; UsageError when unreadable or tampered with."""

    directory = Path(directory)
    if not directory.is_dir():
        raise UsageError(f"corpus directory {directory} does not exist")
    if not (directory / "MANIFEST.json").is_file():
        raise UsageError(f"{directory} has no readable MANIFEST.json; is it a dqverify corpus?")
    manifest = read_json(directory / "MANIFEST.json", "manifest")
    if not isinstance(manifest, dict) or manifest.get("schema") != SCHEMA_ID:
        raise UsageError(f"{directory / 'MANIFEST.json'} is not a {SCHEMA_ID} manifest")
    files = manifest.get("files")
    ids = manifest.get("vectors")
    if not isinstance(files, list) or not isinstance(ids, list):
        raise UsageError(f"{directory / 'MANIFEST.json'} lacks 'files' or 'vectors'")
    if check_hashes:
        for entry in files:
            try:
                name, digest = entry["path"], entry["sha256"]
                if not isinstance(name, str) or not isinstance(digest, str):
                    raise TypeError
                if Path(name).is_absolute() or ".." in Path(name).parts or not _inside(directory / name, directory):
                    raise UsageError(f"{directory / 'MANIFEST.json'} lists {name[:80]!r}, which is outside the corpus")
                actual = _sha256(directory / name)
            except (TypeError, KeyError):
                raise UsageError(f"{directory / 'MANIFEST.json'}: malformed file entry {str(entry)[:80]}") from None
            except OSError:
                raise UsageError(f"corpus file {name[:80]} listed in MANIFEST.json is missing") from None
            if actual != digest:
                raise UsageError(f"corpus file {name} does not match its SHA-256 in MANIFEST.json")
    vectors = []
    validator = _vector_validator()
    for vid in ids:
        if not isinstance(vid, str) or not re.fullmatch(r"[a-z0-9][a-z0-9-]*", vid):
            raise UsageError(f"{directory / 'MANIFEST.json'}: {str(vid)[:80]!r} is not a vector id")
        path = directory / "vectors" / f"{vid}.json"
        vector = read_json(path, "vector")
        if not isinstance(vector, dict) or vector.get("schema") != SCHEMA_ID or vector.get("id") != vid:
            raise UsageError(f"{path} is not a {SCHEMA_ID} vector with id {vid}")
        problem = next(iter(validator.iter_errors(vector)), None)
        if problem is not None:
            where = "/".join(str(p) for p in problem.absolute_path) or "(top level)"
            raise UsageError(f"{path} does not match the vector schema at {where}: {problem.message[:120]}")
        vectors.append(vector)
    return manifest, vectors


def _vector_validator():
    import jsonschema

    return jsonschema.Draft202012Validator(VECTOR_SCHEMA)


def _candidate_answers(candidate: Path, vector: dict) -> dict[str, np.ndarray] | None:
    """Canonical arrays of one vector's candidate outputs; None when the candidate has no file for it."""

    vid = vector["id"]
    for folder in (candidate / "vectors", candidate):
        json_path, mat_path = folder / f"{vid}.json", folder / f"{vid}.mat"
        if json_path.is_file():
            document = parse_json_text(read_input(json_path, "candidate"), "candidate", str(json_path))
            outputs = document.get("outputs") if isinstance(document, dict) else None
            if not isinstance(outputs, dict):
                raise UsageError(f"candidate {json_path} has no 'outputs' object")
            layout, source = "json", outputs
            path = json_path
        elif mat_path.is_file():
            import scipy.io

            try:
                source = scipy.io.loadmat(mat_path)
            except Exception as error:  # scipy raises several types for a bad file
                raise UsageError(f"cannot read candidate {mat_path}: {type(error).__name__}: {error}") from None
            layout, path = "mat", mat_path
        else:
            continue
        answers = {}
        for name, spec in vector["outputs"].items():
            if name not in source:
                continue
            try:
                answers[name] = decode_value(spec, source[name], layout)
            except ValueError as error:
                raise UsageError(f"candidate {path}: output {name}: {error}") from None
        return answers
    return None


# --- verify -------------------------------------------------------------------------------------------
def select_vectors(vectors: list[dict], families: Sequence[str] | None = None,
                   ids: Sequence[str] | None = None) -> list[dict]:
    """The vectors of ``families`` and/or with ``ids`` (both: the union); all when neither is given.
    An unknown family or id, or an empty selection, is a UsageError."""
    if not families and not ids:
        return list(vectors)
    present_families = {v["family"] for v in vectors}
    present_ids = {v["id"] for v in vectors}
    unknown = [f for f in families or () if f not in present_families]
    if unknown:
        raise UsageError(f"the corpus has no famil{'y' if len(unknown) == 1 else 'ies'} {', '.join(unknown)[:200]}; "
                         f"it has {', '.join(sorted(present_families))}")
    missing = [i for i in ids or () if i not in present_ids]
    if missing:
        raise UsageError(f"the corpus has no vector {', '.join(missing)[:200]}")
    wanted_f, wanted_i = set(families or ()), set(ids or ())
    return [v for v in vectors if v["family"] in wanted_f or v["id"] in wanted_i]


def describe_grade(grade: dict) -> str:
    """``X err 1e-15 <= tol 2e-12; Y ...``: one vector's grade in one line."""
    parts = []
    for name, r in grade["outputs"].items():
        if r.get("missing"):
            parts.append(f"{name} missing")
        else:
            parts.append(f"{name} err {r['error']:.3g} {'<=' if r['passed'] else '>'} tol {r['tolerance']:.3g}")
    return "; ".join(parts)


def verify_candidate(directory: Path, candidate: Path, out: TextIO | None = None,
                     families: Sequence[str] | None = None, ids: Sequence[str] | None = None) -> int:
    """Grade ``candidate`` against the corpus in ``directory`` (only the selected ``families`` /
    vector ``ids`` when given); print one line per vector, a summary per family and a verdict."""

    out = sys.stdout if out is None else out

    _, vectors = load_corpus(directory)
    vectors = select_vectors(vectors, families, ids)
    candidate = Path(candidate)
    if not candidate.is_dir():
        raise UsageError(f"candidate directory {candidate} does not exist")
    loaded = [(vector, _candidate_answers(candidate, vector)) for vector in vectors]   # all input errors first
    failed = []
    per_family: dict[str, list[int]] = {}
    for vector, answers in loaded:
        tally = per_family.setdefault(vector["family"], [0, 0])
        tally[1] += 1
        if answers is None:
            failed.append(vector["id"])
            print(f"[FAIL] {vector['id']}: no candidate file ({vector['id']}.json or .mat)", file=out)
            continue
        grade = grade_vector(vector, answers)
        if grade["passed"]:
            tally[0] += 1
        else:
            failed.append(vector["id"])
        print(f"[{'pass' if grade['passed'] else 'FAIL'}] {vector['id']}: {describe_grade(grade)}", file=out)
    for family, (passed, count) in per_family.items():
        print(f"family {family}: {passed} of {count} passed", file=out)
    total = len(vectors)
    if failed:
        print(f"verdict: FAIL ({len(failed)} of {total} vectors failed: {', '.join(failed)})", file=out)
        return EXIT_FAIL
    print(f"verdict: PASS (all {total} vectors)", file=out)
    return EXIT_OK


# --- solve (our float64 candidate) -------------------------------------------------------------------
def solve_corpus(directory: Path, out_dir: Path) -> list[str]:
    """Run dqverify's float64 solvers on every vector; write ``OUT/vectors/<id>.json`` candidates."""

    out_dir = Path(out_dir)
    refuse_overwrite([("OUT", out_dir)], [("corpus DIR", Path(directory))], directories=True)
    _, vectors = load_corpus(directory)
    check_output_dir(out_dir)
    files: dict[Path, str] = {}                 # all answers first, then every file renamed together
    for vector in vectors:
        answers = float64_answers(vector)
        outputs = {}
        for name, array in answers.items():
            kind = vector["outputs"][name]["type"]
            value = _layout(kind, np.asarray(array, dtype=float))
            outputs[name] = int(value) if kind == "int" else value.tolist()
        document = {"schema": CANDIDATE_SCHEMA, "id": vector["id"], "implementation": "dqverify float64 tier",
                    "outputs": outputs}
        files[out_dir / "vectors" / f"{vector['id']}.json"] = json.dumps(document) + "\n"
    try:
        (out_dir / "vectors").mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise UsageError(f"cannot create {out_dir}: {error.strerror}") from None
    write_all_atomic(files)
    return [str(path) for path in files]


# --- peers ---------------------------------------------------------------------------------------------
def peers_command(directory: Path, names: Sequence[str] | None, families: Sequence[str] | None,
                  ids: Sequence[str] | None, output: Path | None, out: TextIO | None = None,
                  json_path: Path | None = None) -> int:
    """Grade the public implementations of :mod:`dqverify.cli.oracle_peers`; print the table, and
    write it as a Markdown section (``output``) and as a ``dqverify.peers/1`` document (``json_path``,
    the input of ``dqverify report --peers``; ``-``: to standard output instead of the table).
    Every output is checked before grading, may not be inside the corpus, and is written atomically."""
    from .oracle_peers import PEERS, grade_peers, peers_document, table_markdown

    out = sys.stdout if out is None else out
    unknown = [n for n in names or () if n not in {p.name for p in PEERS}]
    if unknown:
        raise UsageError(f"unknown peer {', '.join(unknown)[:200]}; peers: {', '.join(p.name for p in PEERS)}")
    json_stdout = json_path is not None and str(json_path) == STDIN
    files = [(label, Path(path)) for label, path in (("--output", output), ("--json", json_path))
             if path is not None and str(path) != STDIN]
    refuse_overwrite(files, [("corpus DIR", Path(directory))], directories=True)
    manifest, vectors = load_corpus(directory)
    selected = select_vectors(vectors, families, ids)
    for _, path in files:
        check_output_file(path)
    seed = manifest.get("seed") if isinstance(manifest.get("seed"), int) else None
    rows, missing = grade_peers(selected, list(names) if names else None, corpus=vectors, seed=seed)
    table = table_markdown(rows)
    document = peers_document(rows, missing, manifest,
                              {"peers": names, "families": families, "vectors": ids})
    text = json.dumps(document, indent=1, allow_nan=False) + "\n"
    for line in missing:
        print(line, file=sys.stderr if json_stdout else out)
    if json_stdout:
        print(text, end="", file=out)
    else:
        print(table, end="", file=out)
    written: dict[Path, str] = {}
    if output is not None:
        written[Path(output)] = ("## Peer implementations graded by the oracle\n\n"
                                 "Generated by `dqverify oracle peers`. A failing vector is a finding about the peer; "
                                 "a convention difference is labelled as such.\n\n" + "\n".join(missing)
                                 + ("\n\n" if missing else "") + table)
    if json_path is not None and not json_stdout:
        written[Path(json_path)] = text
    if written:
        write_all_atomic(written)
    return EXIT_OK


# --- command line -------------------------------------------------------------------------------------
_EPILOG = """\
exit codes:
  export: 0 written; 2 bad arguments, or DIR holds something other than a dqverify corpus
  verify: 0 every vector passes; 1 some vector fails (or has no candidate file);
          2 the corpus or a candidate file is unreadable or malformed
  solve:  0 written; 2 unreadable corpus
  peers:  0 graded (a peer failing a vector is a finding about the peer); 2 bad arguments,
          unreadable corpus, or an output that cannot be written or lies inside the corpus
"""


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``oracle`` subcommand (export, verify, solve) to ``subparsers``."""

    oracle = subparsers.add_parser("oracle", help="export the reference test vectors, or grade an implementation",
                                   description="Reference oracle for dual quaternion matrix equations "
                                               "(corpus dqverify.vectors/1).",
                                   formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_EPILOG)
    sub = oracle.add_subparsers(dest="oracle_command", metavar="ACTION")
    export = sub.add_parser("export", help="write the corpus to DIR",
                            formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_EPILOG)
    export.add_argument("directory", metavar="DIR", type=Path)
    export.add_argument("--families", nargs="+", metavar="F", default=None,
                        help=f"families to export (default all): {', '.join(FAMILIES)}; commas also separate")
    export.add_argument("--seed", type=int, default=0, metavar="N", help="seed of the random instances (default 0)")
    export.add_argument("--large", nargs="?", const=",".join(map(str, LARGE_SIZES)), default=None, metavar="N,...",
                        help="also write the larger axyb and axyb-hermitian vectors of these sizes "
                             f"(default {','.join(map(str, LARGE_SIZES))}; slow: about a minute for n = 64)")
    verify = sub.add_parser("verify", help="grade CANDIDATE's answers against the corpus in DIR",
                            formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_EPILOG)
    verify.add_argument("directory", metavar="DIR", type=Path)
    verify.add_argument("candidate", metavar="CANDIDATE", type=Path)
    verify.add_argument("--families", nargs="+", metavar="F", default=None,
                        help="grade only these families (commas also separate)")
    verify.add_argument("--vectors", nargs="+", metavar="ID", default=None,
                        help="grade only these vectors (commas also separate; with --families: both)")
    peers = sub.add_parser("peers", help="grade public implementations (quatica, DQ Robotics, OpenCV) on DIR",
                           formatter_class=argparse.RawDescriptionHelpFormatter, epilog=_EPILOG)
    peers.add_argument("directory", metavar="DIR", type=Path)
    peers.add_argument("--peers", nargs="+", metavar="NAME", default=None,
                       help="only these adapters (commas also separate); default all")
    peers.add_argument("--families", nargs="+", metavar="F", default=None, help="only these families")
    peers.add_argument("--vectors", nargs="+", metavar="ID", default=None, help="only these vectors")
    peers.add_argument("--output", type=Path, default=None, metavar="FILE",
                       help="also write the table as a Markdown report section to FILE")
    peers.add_argument("--json", type=Path, default=None, metavar="FILE", dest="json_path",
                       help="also write the rows as JSON (schema dqverify.peers/1, docs/peers.schema.json) to FILE, "
                            "the input of `dqverify report --peers FILE` ('-': to standard output, instead of the table)")
    solve = sub.add_parser("solve", help="write dqverify's own float64 answers for DIR to OUT (a candidate)")
    solve.add_argument("directory", metavar="DIR", type=Path)
    solve.add_argument("out", metavar="OUT", type=Path)
    return oracle


def _split(items: Sequence[str] | None) -> list[str] | None:
    return [x.strip() for item in items for x in item.split(",") if x.strip()] if items else None


def run(args: argparse.Namespace) -> int:
    """Run ``dqverify oracle`` with parsed ``args``."""
    action = getattr(args, "oracle_command", None)
    if action == "export":
        families = None
        if args.families:
            families = [f for item in args.families for f in item.split(",") if f]
        large = ()
        if args.large is not None:
            try:
                large = tuple(int(n) for n in args.large.split(",") if n.strip())
            except ValueError:
                raise UsageError(f"--large takes sizes like 16,32,64; got {args.large[:80]!r}") from None
        manifest = export_corpus(args.directory, families, args.seed, large)
        print(f"wrote {len(manifest['vectors'])} vectors ({len(manifest['files'])} files) to {args.directory}")
        return EXIT_OK
    if action == "verify":
        return verify_candidate(args.directory, args.candidate, families=_split(args.families), ids=_split(args.vectors))
    if action == "peers":
        return peers_command(args.directory, _split(args.peers), _split(args.families), _split(args.vectors),
                             args.output, json_path=args.json_path)
    if action == "solve":
        written = solve_corpus(args.directory, args.out)
        print(f"wrote {len(written)} candidate files to {args.out}")
        return EXIT_OK
    raise UsageError("oracle needs an action: export, verify or solve")
