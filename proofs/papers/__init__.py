"""One module per paper; each exposes ``claims()`` and ``NUMBERED_STATEMENTS``."""
