"""``dqverify``: the command line, one module per sub-command.

Exit codes (a versioned contract, DESIGN.md): 0 every verdict is as expected, 1 some verdict
differs from its expected verdict, 2 usage or input error, 130 interrupted (Ctrl-C), 143
terminated (SIGTERM, handled like Ctrl-C: forked children are killed and nothing is written).

This module imports nothing heavy at the top: the sub-commands (SymPy, numpy, rich) load inside
:func:`main` while Ctrl-C and SIGTERM are *held* (recorded, not raised: see :func:`_hold`), and a
held signal is raised once they have loaded, so a Ctrl-C during start-up ends with exit code 130
and one line, never a traceback, a lost signal or exit code -2.  Failures of the output itself (a closed pipe such as
``| head -1``, a full disk, ``> /dev/full``) and input nested too deeply also end as one line and
exit code 2.
"""
from __future__ import annotations

import os
import signal
import sys
import warnings
from typing import TYPE_CHECKING

from dqverify.errors import InputError

if TYPE_CHECKING:
    import argparse
    from typing import Sequence

__all__ = ["main", "build_parser"]

EXIT_USAGE, EXIT_INTERRUPTED, EXIT_TERMINATED = 2, 130, 143

#: sub-command name -> module name (``dqverify.cli.<name>``) with ``add_parser`` and ``run``
COMMANDS = {"check": "check", "list": "listing", "solve": "solve", "handeye": "handeye", "report": "report",
            "oracle": "oracle"}
_ORDER = ("check", "solve", "handeye", "report", "oracle", "list")


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that every cleanup path for Ctrl-C runs for it too."""


#: Signals that arrived while they were held (see :func:`_hold`), in order of arrival.
_HELD: list[int] = []
#: The handlers SIGINT and SIGTERM had before this module held them (the program's start-up).
_AT_START: dict[int, object] = {}
_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _hold(signum, frame) -> None:
    """Remember a signal instead of raising it; :func:`_release_signals` raises it later.

    Ctrl-C raises KeyboardInterrupt at whatever bytecode runs next, and while the sub-commands
    load that is often inside a third-party import, where it is lost or misreported (issue #19,
    measured under CPU load): mpmath imports gmpy2 under a bare ``except:`` (the Ctrl-C is
    swallowed and the check runs to the end); gmpy2 runs Python code through ``PyRun_String``,
    which makes CPython remember the KeyboardInterrupt as unhandled even after :func:`main`
    caught it, so the process printed the one-line message and then killed itself with SIGINT
    (exit code -2 instead of 130); exceptions in import-lock callbacks and at-fork hooks are
    only printed, as a traceback.  Held signals arrive at one known point instead."""
    _HELD.append(signum)


def _started_as_the_program() -> bool:
    """Whether this process is the ``dqverify`` program (console script or ``python -m dqverify``),
    not a Python program that imports the command line (tests, notebooks)."""
    name = sys.argv[0] if sys.argv and sys.argv[0] else ""
    head, tail = os.path.split(name)
    return tail == "dqverify" or (tail == "__main__.py" and os.path.basename(head) == "dqverify")


def _hold_signals() -> dict[int, object]:
    """Hold SIGINT and SIGTERM (main thread only).  Returns, for each signal held, the handler
    it had before (the one from before start-up if start-up already held it).  A signal that is
    ignored (a background job) or whose handler was not set from Python is left alone."""
    previous: dict[int, object] = {}
    for signum in _SIGNALS:
        try:
            current = signal.getsignal(signum)
            if current is _hold:
                current = _AT_START.get(signum)
            if current is None or current is signal.SIG_IGN:
                continue
            signal.signal(signum, _hold)
            previous[signum] = current
        except (ValueError, OSError):          # not the main thread
            pass
    return previous


def _release_signals(previous: dict[int, object]) -> None:
    """While a command runs: Ctrl-C raises KeyboardInterrupt (the handler it had before) and
    SIGTERM raises :class:`Terminated`.  A signal that was held is raised now, through its
    handler, so it is reported like one that arrives later."""
    for signum, handler in previous.items():
        try:
            signal.signal(signum, _on_sigterm if signum == signal.SIGTERM else handler)
        except (ValueError, OSError):
            pass
    if _HELD:
        first = _HELD[0]
        _HELD.clear()
        if first in previous:
            signal.raise_signal(first)         # runs the handler just installed: raises here


def _restore_signals(previous: dict[int, object]) -> None:
    """After the command: the handlers from before :func:`main`.  The program itself keeps
    holding them instead: its exit code is decided, and a Ctrl-C during the interpreter's
    shutdown must not turn it into a traceback or -2."""
    program = _started_as_the_program()
    for signum, handler in previous.items():
        try:
            signal.signal(signum, _hold if program else handler)
        except (ValueError, OSError):
            pass
    if not program:
        _HELD.clear()


if _started_as_the_program():
    # From here until main() has loaded the sub-commands, Ctrl-C and SIGTERM are held, not raised.
    _AT_START.update(_hold_signals())


def _module(command: str):
    import importlib

    return importlib.import_module(f"dqverify.cli.{COMMANDS[command]}")


def build_parser() -> argparse.ArgumentParser:
    import argparse

    from . import check
    from .errors import OneLineParser

    parser = OneLineParser(
        prog="dqverify",
        description="Verification suite and reference oracle for dual quaternion matrix equations. "
                    "Checks the numbered statements of three papers (axyb, dqsys, sdqo) mechanically.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=check.EPILOG,
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for command in _ORDER:
        _module(command).add_parser(sub)
    return parser


def _on_sigterm(signum, frame):
    """SIGTERM while a command runs: raised like Ctrl-C (forked children are killed, nothing is written)."""
    raise Terminated()


def _quiet_stdout() -> None:
    """After a failed write to stdout: drop what is buffered, so the exit does not fail again."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):
        return
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, fd)
        os.close(devnull)
    except OSError:
        pass


def _error(message: str) -> int:
    try:
        print(f"dqverify: error: {message}", file=sys.stderr)
    except (OSError, ValueError):
        pass
    return EXIT_USAGE


def _first_line(text: str, limit: int = 500) -> str:
    line = text.splitlines()[0] if text else ""
    return line if len(line) <= limit else line[:limit] + "..."


def main(argv: Sequence[str] | None = None) -> int:
    previous = _hold_signals()
    try:
        try:
            try:
                parser = build_parser()            # imports every sub-command: signals are held
                args = parser.parse_args(argv)
                command = _module(args.command) if args.command is not None else None
            finally:
                _release_signals(previous)         # a Ctrl-C from start-up is raised here
            if command is None:
                parser.print_help()
                return EXIT_USAGE
            with warnings.catch_warnings():
                # numpy's overflow/invalid-value warnings would add lines around the one-line
                # messages; every number that reaches the output says how certain it is instead
                warnings.simplefilter("ignore", RuntimeWarning)
                code = command.run(args)
            sys.stdout.flush()
            return code
        except InputError as error:
            return _error(_first_line(str(error)) or type(error).__name__)
        except SystemExit as stop:
            if isinstance(stop.code, str):
                print(_first_line(stop.code), file=sys.stderr)
                return EXIT_USAGE
            return int(stop.code or 0)
        except KeyboardInterrupt as stop:
            terminated = isinstance(stop, Terminated)
            print(f"dqverify: {'terminated' if terminated else 'interrupted'}; nothing was written",
                  file=sys.stderr)
            return EXIT_TERMINATED if terminated else EXIT_INTERRUPTED
        except BrokenPipeError:
            _quiet_stdout()
            return _error("the output was closed before everything was written (broken pipe)")
        except OSError as error:
            _quiet_stdout()
            where = f" ({error.filename})" if getattr(error, "filename", None) else " (standard output)"
            return _error(f"cannot write or read{where}: {error.strerror or error}")
        except RecursionError:
            return _error("the input is nested too deeply")
        except MemoryError:
            return _error("out of memory; the input is too large")
    except KeyboardInterrupt as stop:          # a second Ctrl-C while the first one is reported
        return EXIT_TERMINATED if isinstance(stop, Terminated) else EXIT_INTERRUPTED
    finally:
        _restore_signals(previous)
