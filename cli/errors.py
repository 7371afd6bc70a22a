"""Errors the command line turns into one line on stderr and exit code 2."""

import argparse

from dqverify.errors import InputError

__all__ = ["UsageError", "OneLineParser"]


class UsageError(InputError):
    """Bad arguments or input: one line on stderr, exit code 2."""


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports a bad argument as one line (``SystemExit`` with the message, which
    the command line prints and turns into exit code 2) with a pointer to ``--help``."""

    def error(self, message: str) -> None:
        raise SystemExit(f"dqverify: error: {message} (see `{self.prog} --help`)") from None
