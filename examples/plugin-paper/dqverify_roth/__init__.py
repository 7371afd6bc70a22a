"""Paper ``roth``: Roth's solvability criterion read over the quaternions (a dqverify plugin example).

The entry point ``roth = "dqverify_roth"`` (pyproject.toml) names this module: it has ``KEY``,
``TITLE``, ``NUMBERED_STATEMENTS`` and ``claims()``.
"""
from .paper import KEY, NUMBERED_STATEMENTS, TITLE, claims

__all__ = ["KEY", "TITLE", "NUMBERED_STATEMENTS", "claims"]
