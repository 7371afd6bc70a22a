"""``dqverify``: the command line, one module per sub-command.

Exit codes (a versioned contract, DESIGN.md): 0 every verdict is as expected, 1 some verdict
differs from its expected verdict, 2 usage or input error, 130 interrupted (Ctrl-C), 143
terminated (SIGTERM, handled like Ctrl-C: forked children are killed and nothing is written).

This module imports nothing heavy at the top: the sub-commands (SymPy, numpy, rich) load inside
:func:`main`, after the interrupt handling is in place, so a Ctrl-C during start-up ends with exit
code 130 and one line, not a traceback.  Failures of the output itself (a closed pipe such as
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


#: Signals that arrived before :func:`main` could handle them (while the program starts).
_EARLY: list[int] = []


def _defer(signum, frame) -> None:
    _EARLY.append(signum)


def _started_as_the_program() -> bool:
    """Whether this process is the ``dqverify`` program (console script or ``python -m dqverify``),
    not a Python program that imports the command line (tests, notebooks)."""
    name = sys.argv[0] if sys.argv and sys.argv[0] else ""
    head, tail = os.path.split(name)
    return tail == "dqverify" or (tail == "__main__.py" and os.path.basename(head) == "dqverify")


if _started_as_the_program():
    # From here until main() runs, Ctrl-C and SIGTERM are remembered, not raised: main() raises
    # them inside its handlers, so an interrupted start-up still ends with 130 (143) and one line.
    try:
        signal.signal(signal.SIGINT, _defer)
        signal.signal(signal.SIGTERM, _defer)
    except (ValueError, OSError):
        pass


def _take_early_signals() -> None:
    """Restore the normal handlers (if start-up deferred them) and raise a signal that came early."""
    try:
        if signal.getsignal(signal.SIGINT) is _defer:
            signal.signal(signal.SIGINT, signal.default_int_handler)
    except (ValueError, OSError):
        pass
    if _EARLY:
        first = _EARLY[0]
        _EARLY.clear()
        raise Terminated() if first == signal.SIGTERM else KeyboardInterrupt()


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
    raise Terminated()


def _install_sigterm():
    """SIGTERM raises :class:`Terminated` while a command runs (main thread only); the previous
    handler, to restore, or None when nothing was installed."""
    try:
        return signal.signal(signal.SIGTERM, _on_sigterm)
    except (ValueError, OSError):              # not the main thread
        return None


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
    previous = None
    try:
        try:
            previous = _install_sigterm()
            _take_early_signals()
            parser = build_parser()
            args = parser.parse_args(argv)
            if args.command is None:
                parser.print_help()
                return EXIT_USAGE
            with warnings.catch_warnings():
                # numpy's overflow/invalid-value warnings would add lines around the one-line
                # messages; every number that reaches the output says how certain it is instead
                warnings.simplefilter("ignore", RuntimeWarning)
                code = _module(args.command).run(args)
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
        if previous is not None and previous is not _defer:
            try:
                signal.signal(signal.SIGTERM, previous)
            except (ValueError, OSError):
                pass
