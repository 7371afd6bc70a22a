"""Shared test setup: a derandomized, bounded Hypothesis profile for CI, and one import name.

pytest puts the checkout on ``sys.path``, where the folders ``symbolic/``, ``numeric/``, ... would
import as top-level packages: a second copy of the code under another name.  The finder below
refuses them, so every test (and every doctest) uses the installed ``dqverify.*`` names only.
"""
import importlib.abc
import sys

from hypothesis import HealthCheck, settings

FOLDER_NAMES = frozenset({"symbolic", "numeric", "proofs", "reports", "cli"})


class _OnlyDqverify(importlib.abc.MetaPathFinder):
    def find_spec(self, fullname, path=None, target=None):
        if fullname.partition(".")[0] in FOLDER_NAMES:
            raise ImportError(f"import dqverify.{fullname}, not the folder name {fullname!r} (one import name)")
        return None


sys.meta_path.insert(0, _OnlyDqverify())

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.load_profile("ci")

# A run started as a background job of a non-interactive shell (`make test &`, some CI runners)
# inherits SIGINT ignored, and dqverify, like Python itself, keeps an inherited SIG_IGN (a
# background job must not die of the terminal's Ctrl-C).  The signal tests need the interactive
# disposition, so the suite restores it for itself and for the commands it starts.
import signal  # noqa: E402

for _signum, _handler in ((signal.SIGINT, signal.default_int_handler), (signal.SIGTERM, signal.SIG_DFL)):
    if signal.getsignal(_signum) == signal.SIG_IGN:
        signal.signal(_signum, _handler)
