"""Shared by the signal tests (tests/test_robustness.py, tests/test_hostile.py): a ``dqverify check``
in a subprocess whose one claim sleeps in a forked child, interrupted by SIGINT or SIGTERM.

The checks are what a user needs, on a machine of any speed: the exit code and the one line on
stderr, no traceback, the previous results file untouched, and no child left computing.  Timeouts
are generous (the machine may be busy); a signal that is lost shows as a command still running
long after it, never as a slow pass: the claim sleeps far longer than any timeout here.
"""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: how long the claim's check sleeps in the child: longer than every timeout below
CLAIM_SECONDS = 600
#: seconds for the command to start and fork the child; for it to end after the signal
START_TIMEOUT, END_TIMEOUT = 120, 60

PREVIOUS = "previous results\n"

MESSAGES = {signal.SIGINT: (130, "dqverify: interrupted; nothing was written"),
            signal.SIGTERM: (143, "dqverify: terminated; nothing was written")}


def slow_check_script(results: Path, pidfile: Path, jobs: int = 2) -> str:
    """A Python program: ``dqverify check --json results`` over one claim whose check writes its
    process id to ``pidfile`` and then sleeps :data:`CLAIM_SECONDS` (in a forked child)."""
    return textwrap.dedent(f"""
        import os, sys, time
        from dqverify.cli import claims as cli_claims
        from dqverify.cli.main import main as cli_main
        from dqverify.proofs.model import Check, CheckResult, Claim, Verdict
        from dqverify.proofs.registry import Registry

        def slow(context):
            with open({str(pidfile)!r} + ".tmp", "w") as out:
                out.write(str(os.getpid()))
            os.replace({str(pidfile)!r} + ".tmp", {str(pidfile)!r})
            time.sleep({CLAIM_SECONDS})
            return CheckResult("proved", "slept", "exact")

        claim = Claim(id="axyb:slow", title="t", statement="s", expected=Verdict.PROVED,
                      checks=(Check("sleeps", "exact", slow),))
        cli_claims.default_registry = lambda: Registry((claim,))
        sys.exit(cli_main(["check", "--no-progress", "--jobs", "{jobs}", "--json", {str(results)!r}]))
    """)


def running(pid: int) -> bool:
    """Whether process ``pid`` exists and is not a zombie (a zombie computes nothing)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    return "\nState:\tZ" not in status


def _kill(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


def interrupt_a_running_check(tmp_path: Path, signum: int, jobs: int = 2) -> None:
    """Start the slow check, wait until its child computes, send ``signum`` to the command, and
    assert: it ends (within :data:`END_TIMEOUT` s) with exit code 130 (SIGINT) or 143 (SIGTERM)
    and exactly one line on stderr, no traceback, the results file unchanged, and the child gone."""
    results, pidfile = tmp_path / "r.json", tmp_path / "child.pid"
    results.write_text(PREVIOUS)
    process = subprocess.Popen([sys.executable, "-c", slow_check_script(results, pidfile, jobs)], cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    child = None
    try:
        deadline = time.monotonic() + START_TIMEOUT
        while not pidfile.exists():
            if process.poll() is not None or time.monotonic() > deadline:
                out, err = process.communicate()
                raise AssertionError(f"the check never started (exit code {process.returncode}): {err}")
            time.sleep(0.02)
        child = int(pidfile.read_text())
        process.send_signal(signum)
        try:
            out, err = process.communicate(timeout=END_TIMEOUT)
        except subprocess.TimeoutExpired:
            raise AssertionError(f"signal {signum} was lost: the command still runs {END_TIMEOUT} s after it, "
                                 f"waiting for its claim") from None
        code, message = MESSAGES[signum]
        assert "Traceback" not in err, err
        assert err.splitlines() == [message], err
        assert process.returncode == code, (process.returncode, err)
        assert results.read_text() == PREVIOUS, "the results file was written"
        # the command kills and reaps its child before it exits; the kernel's parent-death signal
        # is the fallback, so allow it a moment on a busy machine
        deadline = time.monotonic() + 10
        while running(child) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not running(child), "the child process still runs"
    finally:
        if process.poll() is None:
            _kill(process.pid)
            process.communicate()
        if child is not None and running(child):
            _kill(child)
