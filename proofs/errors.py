"""Errors the command line turns into one line on stderr and exit code 2."""

__all__ = ["UsageError"]


class UsageError(Exception):
    """Bad arguments or input: one line on stderr, exit code 2."""
