"""``dqverify``: the command line, one module per sub-command.

Exit codes (a versioned contract, DESIGN.md): 0 every verdict is as expected, 1 some verdict
differs from its expected verdict, 2 usage or input error, 130 interrupted.
"""
from __future__ import annotations

import argparse
import sys
from typing import Sequence

from dqverify.errors import InputError

from . import check, handeye, listing, oracle, report, solve
from .errors import OneLineParser

__all__ = ["main", "build_parser"]

EXIT_USAGE, EXIT_INTERRUPTED = 2, 130

#: sub-command name -> module with ``add_parser(subparsers)`` and ``run(args) -> exit code``
COMMANDS = {"check": check, "list": listing, "solve": solve, "handeye": handeye, "report": report,
            "oracle": oracle}


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="dqverify",
        description="Verification suite and reference oracle for dual quaternion matrix equations. "
                    "Checks the numbered statements of three papers (axyb, dqsys, sdqo) mechanically.",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog=check.EPILOG,
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for module in (check, solve, handeye, report, oracle, listing):
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return EXIT_USAGE
        return COMMANDS[args.command].run(args)
    except InputError as error:
        print(f"dqverify: error: {str(error).splitlines()[0] if str(error) else type(error).__name__}",
              file=sys.stderr)
        return EXIT_USAGE
    except SystemExit as stop:
        if isinstance(stop.code, str):
            print(stop.code, file=sys.stderr)
            return EXIT_USAGE
        return int(stop.code or 0)
    except KeyboardInterrupt:
        print("dqverify: interrupted; nothing was written", file=sys.stderr)
        return EXIT_INTERRUPTED
