"""Run one computation in a forked child with a wall-clock budget (the command line's one helper).

``dqverify solve`` runs its reference solutions this way (``--reference-budget``) and
``dqverify check --replay`` its replay of a stored counterexample (the claim's ``--timeout``):
an input edited to larger sizes cannot run unbounded, and the caller turns an exceeded budget
into its own one-line message.  (The claim runner, :mod:`dqverify.proofs.runner`, keeps its own
pool of children: it runs many claims at once.)

:func:`run_within_budget` returns ``("ok", value)``, ``("timeout", last progress message)`` or
``("error", one-line message)``; it never raises for what the computation raised.  The child
ignores Ctrl-C (the parent handles it and kills the child), dies with the parent (Linux
``PR_SET_PDEATHSIG``), and is killed once the budget is spent or the parent is done.  Without a
budget (0) or without ``fork``, the computation runs in this process.

>>> run_within_budget(lambda progress: 6 * 7, 0)
('ok', 42)
>>> run_within_budget(lambda progress: 1 / 0, 0, errors=(ArithmeticError,))
('error', 'ZeroDivisionError: division by zero')
"""
from __future__ import annotations

import sys
import time
from typing import Any, Callable

__all__ = ["run_within_budget", "say", "one_line", "fork_available", "die_with_parent", "one_blas_thread"]

#: Longest error message passed back from a child (one line, cut).
MAX_MESSAGE = 300


def one_line(message: object) -> str:
    """``message`` with every run of whitespace (newlines too) turned into one space."""
    return " ".join(str(message).split())


def say(message: str) -> None:
    """One line on stderr, flushed; a closed or broken stderr is ignored."""
    try:
        print(message, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def fork_available() -> bool:
    """Whether computations can run in forked children (POSIX 'fork' start method)."""
    import multiprocessing

    return "fork" in multiprocessing.get_all_start_methods()


def run_within_budget(compute: Callable[[Callable[[str], None]], Any], budget: float, *,
                      name: str = "dqverify child",
                      line: Callable[[str, float], str] | None = None,
                      progress_after: float = 2.0, progress_every: float = 5.0,
                      errors: tuple[type[BaseException], ...] = (ArithmeticError, ValueError, MemoryError),
                      single_thread_blas: bool = False) -> tuple[str, Any]:
    """``compute(progress)`` in a forked child killed after ``budget`` seconds.

    Parameters
    ----------
    compute
        The computation; it may call ``progress(text)`` to say where it is.  Its value must be
        picklable (it crosses a pipe).
    budget
        Seconds of wall-clock time; ``0`` runs ``compute`` in this process without a limit (as
        does a platform without ``fork``).  In this process, only ``errors`` become
        ``("error", message)``; anything else propagates.
    line
        ``line(text, elapsed_seconds)`` formats a progress message for stderr; ``None`` relays none.
        Messages appear once ``progress_after`` seconds have passed, and a line every
        ``progress_every`` seconds says the computation is still running.
    single_thread_blas
        In the child only: OpenBLAS on one thread (see :func:`one_blas_thread`).

    Returns
    -------
    ``("ok", value)``, ``("timeout", last progress message or "running")`` or ``("error", message)``.
    """
    started = time.monotonic()

    def relay(text: str) -> None:
        if line is not None:
            say(line(text, time.monotonic() - started))

    if not budget or not fork_available():
        def progress(text: str) -> None:
            if time.monotonic() - started >= progress_after:
                relay(str(text))
        try:
            return "ok", compute(progress)
        except errors as error:
            return "error", one_line(f"{type(error).__name__}: {error}")[:MAX_MESSAGE]

    import multiprocessing
    import os
    import signal
    import warnings

    fork = multiprocessing.get_context("fork")
    receive, send = fork.Pipe(duplex=False)

    def child() -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)       # the parent handles Ctrl-C and kills us
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        die_with_parent()
        if single_thread_blas:
            one_blas_thread()
        try:
            value = compute(lambda text: send.send(("progress", str(text))))
            send.send(("ok", value))
        except BaseException as error:                     # reported as one line by the parent
            send.send(("error", one_line(f"{type(error).__name__}: {error}")[:MAX_MESSAGE]))
        finally:
            send.close()

    for stream in (sys.stdout, sys.stderr):                # nothing buffered is written twice
        try:
            stream.flush()
        except (AttributeError, OSError, ValueError):
            pass
    process = fork.Process(target=child, daemon=True, name=name)
    from dqverify.proofs.runner import _signals_held    # a Ctrl-C during the fork is raised after it (issue #19)

    with _signals_held(), warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)   # "multi-threaded, fork() may deadlock" (3.12+)
        process.start()
    send.close()
    deadline = started + budget
    last, said = "running", None
    try:
        while True:
            now = time.monotonic()
            if now >= deadline:
                return "timeout", last
            elapsed = now - started
            if line is not None and elapsed >= progress_after and (said is None or now - said >= progress_every):
                relay(last)
                said = now
            wait = deadline - now
            if line is not None:
                if elapsed < progress_after:
                    wait = min(wait, progress_after - elapsed)
                else:
                    wait = min(wait, progress_every - (now - said))
            if not receive.poll(max(wait, 0.0)):
                continue
            try:
                kind, value = receive.recv()
            except EOFError:
                process.join(1.0)                          # it has closed the pipe: it is ending
                code = process.exitcode if process.exitcode is not None else "unknown"
                return "error", f"the child process ended without a result (exit code {code})"
            if kind == "progress":
                last = value
                if line is not None and time.monotonic() - started >= progress_after:
                    relay(last)
                    said = time.monotonic()
                continue
            return kind, value
    finally:
        if process.is_alive():
            try:
                os.kill(process.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        process.join()
        receive.close()


def one_blas_thread() -> None:
    """In a child only (a forked copy that exits when done): OpenBLAS on one thread.

    The references' float64 work is a few products and one Cholesky factorization of a Gram matrix
    of at most 1000 rows (milliseconds on one core).  OpenBLAS threads that spin for a busy core
    can make the same calls take seconds on a loaded machine.  Linux with numpy's OpenBLAS only;
    elsewhere, or if the library is not found, nothing changes.
    """
    try:
        import ctypes

        with open("/proc/self/maps") as maps:
            paths = {line.split()[-1] for line in maps if "openblas" in line.split()[-1].lower()
                     and ".so" in line.split()[-1]}
        for path in sorted(paths):
            library = ctypes.CDLL(path)
            for name in ("scipy_openblas_set_num_threads64_", "openblas_set_num_threads64_",
                         "scipy_openblas_set_num_threads", "openblas_set_num_threads"):
                setter = getattr(library, name, None)
                if setter is not None:
                    setter(1)
                    break
    except (OSError, AttributeError, ValueError):
        pass


def die_with_parent() -> None:
    """Linux: the kernel kills this (child) process when its parent dies, however it dies."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes
        import signal

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL, 0, 0, 0)     # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
