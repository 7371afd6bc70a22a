"""One JSON reader and one atomic writer for every command.

Writing goes to a temporary file beside the target, which is then renamed into place: an
interrupted or failing write leaves the previous file intact and no temporary behind.  Files are
made world-readable (0644), like files written with ``open``.  Reading turns every failure into
one :class:`~dqverify.cli.errors.UsageError` line.
"""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

from .errors import UsageError

__all__ = ["read_json", "write_atomic", "write_bytes_atomic", "write_text_atomic"]


def read_json(path: str | Path, what: str) -> Any:
    """Parse the JSON file ``path`` (``what`` names it in messages: "baseline", "problem", ...)."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        raise UsageError(f"{what} {path} does not exist") from None
    except IsADirectoryError:
        raise UsageError(f"{what} {path} is a directory") from None
    except OSError as error:
        raise UsageError(f"cannot read {what} {path}: {error.strerror or error}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise UsageError(f"{what} {path} is not UTF-8 text") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as error:
        raise UsageError(f"{what} {path} is not JSON: {error.msg} at line {error.lineno} column {error.colno}") from None
    except (ValueError, RecursionError) as error:
        raise UsageError(f"{what} {path} is not usable JSON: {type(error).__name__}") from None


def write_bytes_atomic(path: str | Path, data: bytes, mode: int = 0o644) -> None:
    path = Path(path)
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
