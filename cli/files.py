"""One JSON reader and one atomic writer for every command, and the checks of paths before a run.

Writing goes to a temporary file beside the target, which is then renamed into place: an
interrupted or failing write leaves the previous file intact and no temporary behind.  Files are
made world-readable (0644), like files written with ``open``.  Several outputs of one command
(:func:`write_all_atomic`) are all written to temporaries first and renamed only when every one
is complete.  Reading turns every failure into one :class:`~dqverify.cli.errors.UsageError` line.

Inputs (:func:`read_input`) are read once, so FIFOs, ``/dev/stdin`` and process substitution
work; ``-`` is standard input; at most :data:`MAX_INPUT_BYTES` bytes are read (``/dev/zero``
is refused at once).  Before a run, :func:`check_output_file` / :func:`check_output_dir` make
sure the results can be written, and :func:`refuse_overwrite` that no output is an input or
another output.
"""
from __future__ import annotations

import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from .errors import UsageError

__all__ = ["read_json", "read_input", "parse_json_text", "write_atomic", "write_bytes_atomic",
           "write_text_atomic", "write_all_atomic", "check_output_file", "check_output_dir",
           "refuse_overwrite", "MAX_INPUT_BYTES", "STDIN"]

#: No input file is read beyond this many bytes (the largest problem any tier accepts, 4.2 million
#: real unknowns in structured float64, is about 30 MB of JSON).
MAX_INPUT_BYTES = 64 * 1024 * 1024
#: The name that means standard input.
STDIN = "-"


#: Inputs are read this many bytes at a time (memory grows with the input, not with the limit).
READ_CHUNK = 1 << 20


def _read_capped(handle, limit: int) -> bytes:
    """At most ``limit + 1`` bytes of ``handle``, read in chunks until the end or past the limit."""
    data = bytearray()
    while len(data) <= limit:
        chunk = handle.read(min(READ_CHUNK, limit + 1 - len(data)))
        if not chunk:
            break
        data += chunk
    return bytes(data)


def read_input(path: str | Path, what: str, limit: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of ``path`` (``-``: standard input), read once and at most ``limit`` of them
    (one byte more tells that the input is larger: it is refused before anything is parsed)."""
    if str(path) == STDIN:
        stream = getattr(sys.stdin, "buffer", None)
        if stream is None:
            raise UsageError(f"cannot read {what} from standard input")
        raw = _read_capped(stream, limit)
        shown = "(standard input)"
    else:
        path = Path(path)
        shown = str(path)
        try:
            with open(path, "rb") as handle:
                raw = _read_capped(handle, limit)
        except FileNotFoundError:
            raise UsageError(f"cannot read {what} {path}: no such file (it does not exist)") from None
        except IsADirectoryError:
            raise UsageError(f"cannot read {what} {path}: it is a directory") from None
        except OSError as error:
            raise UsageError(f"cannot read {what} {path}: {error.strerror or error}") from None
    if len(raw) > limit:
        raise UsageError(f"{what} {shown} is larger than {limit // (1024 * 1024)} MiB; refusing to read it")
    return raw


def _no_duplicates(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"duplicate key {key[:40]!r}")
        out[key] = value
    return out


def parse_json_text(raw: bytes, what: str, shown: str, **options: Any) -> Any:
    """Parse UTF-8 JSON bytes (a leading byte-order mark is allowed); duplicate keys, nesting too
    deep and malformed text are one :class:`UsageError` line each."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise UsageError(f"{what} {shown} is not UTF-8 text") from None
    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates, **options)
    except json.JSONDecodeError as error:
        raise UsageError(f"{what} {shown} is not JSON: {error.msg} at line {error.lineno} column {error.colno}") from None
    except RecursionError:
        raise UsageError(f"{what} {shown} is nested too deeply") from None
    except ValueError as error:
        raise UsageError(f"{what} {shown} is not usable JSON: {str(error)[:120]}") from None


def read_json(path: str | Path, what: str) -> Any:
    """Parse the JSON file ``path`` (``what`` names it in messages: "baseline", "problem", ...)."""
    raw = read_input(path, what)
    return parse_json_text(raw, what, "(standard input)" if str(path) == STDIN else str(path))


def _special(path: Path) -> bool:
    """An existing target that is not a regular file (``/dev/stdout``, ``/dev/null``, a FIFO): it is
    written in place, never replaced by a rename (which would put a file where the device was)."""
    try:
        return path.exists() and not path.is_file() and not path.is_dir()
    except OSError:
        return False


def write_bytes_atomic(path: str | Path, data: bytes, mode: int = 0o644) -> None:
    path = Path(path)
    if _special(path):
        with open(path, "wb") as handle:
            handle.write(data)
        return
    directory = path.parent if str(path.parent) else Path(".")
    fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        os.chmod(temporary, mode)
        os.replace(temporary, path)
    except BaseException:
        try:
            os.unlink(temporary)
        except OSError:
            pass
        raise


def write_text_atomic(path: str | Path, text: str) -> None:
    write_bytes_atomic(path, text.encode("utf-8"))


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` atomically; a missing directory is a one-line :class:`UsageError`."""
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise UsageError(f"cannot write {path}: directory {directory} does not exist")
    write_bytes_atomic(path, data.encode("utf-8") if isinstance(data, str) else data)


def write_all_atomic(files: dict) -> None:
    """Write every ``{path: str | bytes}`` to a temporary beside it, then rename them all: an
    interruption or failure before the renames leaves every previous file as it was."""
    temporaries: list[tuple[str, Path]] = []
    special = {Path(p): d for p, d in files.items() if _special(Path(p))}
    try:
        for path, data in files.items():
            path = Path(path)
            if path in special:
                continue
            directory = path.parent if str(path.parent) else Path(".")
            if not directory.is_dir():
                raise UsageError(f"cannot write {path}: directory {directory} does not exist")
            fd, temporary = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
            temporaries.append((temporary, path))
            with os.fdopen(fd, "wb") as handle:
                handle.write(data.encode("utf-8") if isinstance(data, str) else data)
            os.chmod(temporary, 0o644)
        while temporaries:
            temporary, path = temporaries[0]
            os.replace(temporary, path)
            temporaries.pop(0)
        for path, data in special.items():              # devices and FIFOs last, in place
            write_bytes_atomic(path, data.encode("utf-8") if isinstance(data, str) else data)
    finally:
        for temporary, _ in temporaries:
            try:
                os.unlink(temporary)
            except OSError:
                pass


def _probe(directory: Path, shown: Path) -> None:
    """Create and remove a temporary file in ``directory`` (the honest test of writability)."""
    try:
        fd, temporary = tempfile.mkstemp(prefix=".dqverify-probe.", dir=directory)
        os.close(fd)
        os.unlink(temporary)
    except OSError as error:
        raise UsageError(f"cannot write {shown}: {error.strerror or error} (checked before running)") from None


def check_output_file(path: str | Path | None) -> None:
    """Before a run: ``path`` can be written (its directory exists and takes files; it is not a
    directory itself).  ``None`` (no output asked for) passes."""
    if path is None:
        return
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise UsageError(f"cannot write {path}: directory {directory} does not exist")
    if path.is_dir():
        raise UsageError(f"cannot write {path}: it is a directory")
    if _special(path):
        if not os.access(path, os.W_OK):
            raise UsageError(f"cannot write {path}: permission denied (checked before running)")
        return
    _probe(directory, path)


def check_output_dir(directory: str | Path) -> None:
    """Before a run: ``directory`` is a directory that takes files, or can be created (the
    nearest existing ancestor takes files)."""
    directory = Path(directory)
    if directory.exists():
        if not directory.is_dir():
            raise UsageError(f"cannot write into {directory}: it exists and is not a directory")
        _probe(directory, directory)
        return
    ancestor = directory.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise UsageError(f"cannot create {directory}: {ancestor} is not a directory")
    _probe(ancestor, directory)


def _same(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.realpath(a) == os.path.realpath(b)


def _inside(inner: Path, outer: Path) -> bool:
    inner, outer = Path(os.path.realpath(inner)), Path(os.path.realpath(outer))
    return inner == outer or outer in inner.parents


def refuse_overwrite(outputs: list, inputs: list, *, directories: bool = False) -> None:
    """One :class:`UsageError` when an output is an input or another output.

    ``outputs`` and ``inputs`` are ``(label, path or None)`` pairs.  With ``directories``, the
    paths are directories and one lying inside the other counts as the same."""
    outputs = [(label, Path(p)) for label, p in outputs if p is not None and str(p) != STDIN]
    inputs = [(label, Path(p)) for label, p in inputs if p is not None and str(p) != STDIN]
    clash = (lambda a, b: _inside(a, b) or _inside(b, a)) if directories else _same
    for index, (label, path) in enumerate(outputs):
        for other_label, other in outputs[index + 1:]:
            if clash(path, other):
                raise UsageError(f"{label} {path} and {other_label} {other} are the same file; give each "
                                 f"output its own path")
        for other_label, other in inputs:
            if clash(path, other):
                relation = "lies inside or contains" if directories else "is also"
                raise UsageError(f"{label} {path} {relation} the {other_label} {other}; refusing to overwrite an "
                                 f"input: write the output elsewhere")
