"""The one error class for bad input, shared by every layer.

The algebra, the registry and the views raise :class:`InputError` (or a subclass) when a user's
value or a file from someone else cannot be used; the command line turns it into one line on
stderr and exit code 2.  It is a ``ValueError``, so library callers can catch either.
"""

__all__ = ["InputError"]


class InputError(ValueError):
    """A value or file that cannot be used, with a one-line message that says what to do."""
