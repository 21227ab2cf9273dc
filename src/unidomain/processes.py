"""Child processes that never outlive us: own process group, signals forwarded, a watchdog.

Every command that starts child processes runs them with `run_child` and keeps their files in
`temporary_folder`, inside `forward_signals()`:

- each child runs in its own process group (session), so everything it starts can be killed
  together; on any exit from `run_child` (normal, timeout, exception) the group gets SIGKILL;
- `forward_signals()` turns SIGTERM/SIGINT into an `Interrupted` exception (exit code 143/130)
  after forwarding the signal to every live child group, so `finally` blocks clean up;
- a watchdog process per Python process holds the read end of a pipe; when we die without a
  chance to clean up (SIGKILL), the pipe closes and the watchdog kills the registered groups
  and removes the registered temporary folders.

All functions are safe to call from several threads at once.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import FrameType

GRACE_S = 2.0
"""After an interrupt was forwarded, seconds a child group gets to exit before SIGKILL."""

# The watchdog: reads registrations until EOF (we exited or were killed), then kills what is
# still registered. It needs nothing but the standard library and runs isolated (-I -S).
_WATCHDOG = r"""
import os, signal, sys
signal.signal(signal.SIGINT, signal.SIG_IGN)
groups, dirs = set(), set()
for line in sys.stdin.buffer:
    op, _, arg = line.strip().partition(b" ")
    try:
        if op == b"g":
            groups.add(int(arg))
        elif op == b"G":
            groups.discard(int(arg))
        elif op == b"d":
            dirs.add(bytes.fromhex(arg.decode()))
        elif op == b"D":
            dirs.discard(bytes.fromhex(arg.decode()))
    except ValueError:
        pass
for g in groups:
    try:
        os.killpg(g, signal.SIGKILL)
    except OSError:
        pass
if dirs:
    import shutil
    for d in dirs:
        shutil.rmtree(d, ignore_errors=True)
"""


class Interrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived; children were stopped. `exit_code` is 128 + the signal."""

    def __init__(self, signum: int) -> None:
        super().__init__(signum)
        self.signum = signum
        self.exit_code = 128 + signum

    @property
    def signal_name(self) -> str:
        """The signal's name, e.g. SIGTERM."""
        return signal.Signals(self.signum).name

    def __str__(self) -> str:
        return f"interrupted by {self.signal_name}"


@dataclass
class Finished:
    """How a child ended: exit code (negative: killed by that signal), its output, time."""

    returncode: int | None
    output: str
    elapsed_s: float
    timed_out: bool = False


class _Registry:
    """Live child groups and temporary folders, mirrored to the watchdog process."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.groups: set[int] = set()
        self.dirs: set[Path] = set()
        self.stop_signal = 0  # set when an interrupt asked every child to stop
        self._watchdog: subprocess.Popen[bytes] | None = None
        self._owner = 0

    def _start_watchdog(self) -> subprocess.Popen[bytes] | None:
        try:
            proc = subprocess.Popen(
                [sys.executable, "-I", "-S", "-c", _WATCHDOG],
                stdin=subprocess.PIPE,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
                start_new_session=True,
            )
        except OSError:
            return None
        self._owner = os.getpid()
        assert proc.stdin is not None
        # A new watchdog learns everything that is live now.
        lines = [f"g {g}\n" for g in self.groups] + [f"d {_hex(d)}\n" for d in self.dirs]
        with contextlib.suppress(OSError):
            proc.stdin.write("".join(lines).encode())
            proc.stdin.flush()
        return proc

    def tell(self, line: str) -> None:
        """Send one registration line to the watchdog (started or restarted as needed)."""
        wd = self._watchdog
        if wd is None or self._owner != os.getpid() or wd.poll() is not None:
            self._watchdog = wd = self._start_watchdog()
            if wd is None:
                return
            # The watchdog was started after the sets were updated: it knows the line already.
            return
        assert wd.stdin is not None
        try:
            wd.stdin.write(line.encode())
            wd.stdin.flush()
        except OSError:
            self._watchdog = self._start_watchdog()

    def close(self) -> None:
        """At exit: close the pipe (the watchdog then finds nothing left and ends)."""
        wd = self._watchdog
        if wd is None or self._owner != os.getpid():
            return
        with contextlib.suppress(OSError):
            assert wd.stdin is not None
            wd.stdin.close()
        with contextlib.suppress(subprocess.TimeoutExpired):
            wd.wait(timeout=2)


def _hex(path: Path) -> str:
    return os.fsencode(path).hex()


_REGISTRY = _Registry()
atexit.register(_REGISTRY.close)


def _register_group(pgid: int) -> None:
    with _REGISTRY.lock:
        _REGISTRY.groups.add(pgid)
        _REGISTRY.tell(f"g {pgid}\n")


def _unregister_group(pgid: int) -> None:
    with _REGISTRY.lock:
        _REGISTRY.groups.discard(pgid)
        _REGISTRY.tell(f"G {pgid}\n")


def kill_group(pgid: int, sig: int = signal.SIGKILL) -> None:
    """Send `sig` to a process group; a group that is gone already is fine."""
    with contextlib.suppress(ProcessLookupError, PermissionError):
        os.killpg(pgid, sig)


def live_groups() -> list[int]:
    """Process groups of children that are running now (for tests and diagnostics)."""
    return sorted(_REGISTRY.groups)


def stop_all(sig: int = signal.SIGTERM) -> None:
    """Forward `sig` to every live child group and refuse new children until `clear_stop()`.

    Safe inside a signal handler: it takes no lock.
    """
    _REGISTRY.stop_signal = sig
    for pgid in list(_REGISTRY.groups):
        kill_group(pgid, sig)


def clear_stop() -> None:
    """Allow new children again after `stop_all`."""
    _REGISTRY.stop_signal = 0


def _reap(proc: subprocess.Popen[bytes], grace_s: float) -> None:
    """Give an interrupted child `grace_s` to exit, then kill its group and reap it."""
    _exited_within(proc, grace_s)
    _kill_then_reap(proc)


def _kill_then_reap(proc: subprocess.Popen[bytes]) -> None:
    """SIGKILL the child's group, then reap the child, in that order.

    Until it is reaped, an exited child is a zombie that keeps its pid, so its process group
    id still names its own group. Reaped first, the pid is free, and with pids recycled within
    seconds on a busy machine (pid_max is often 32768) the kill could hit an unrelated new
    process group that took the number (another test's planner, killed with exit -9).
    """
    kill_group(proc.pid)
    _unregister_group(proc.pid)  # before the pid is free: `stop_all` must not name it after
    proc.wait()


def run_child(
    cmd: Sequence[str],
    *,
    cwd: str | Path | None = None,
    env: Mapping[str, str] | None = None,
    timeout_s: float | None = None,
) -> Finished:
    """Run `cmd` in its own process group, capture stdout+stderr, and kill the whole group on
    any way out (timeout: SIGKILL and `timed_out`; exception: forwarded stop, then SIGKILL).

    Output goes to an anonymous temporary file, so a grandchild that outlives the child
    cannot keep us waiting. Raises `Interrupted` without starting anything when an interrupt
    is in progress, and `OSError` when the program cannot be started.
    """
    if _REGISTRY.stop_signal:
        raise Interrupted(_REGISTRY.stop_signal)
    with tempfile.TemporaryFile() as sink:
        start = time.perf_counter()
        proc = subprocess.Popen(
            list(cmd),
            cwd=cwd,
            env=dict(env) if env is not None else None,
            stdin=subprocess.DEVNULL,
            stdout=sink,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        timed_out = _wait(proc, timeout_s)
        elapsed = time.perf_counter() - start
        sink.seek(0)
        output = sink.read().decode("utf-8", errors="replace")
    return Finished(proc.returncode, output, elapsed, timed_out)


def _exited_within(proc: subprocess.Popen[bytes], timeout_s: float | None) -> bool:
    """Wait until the child exits or `timeout_s` passes; True when it exited. The child is
    not reaped where that can be avoided (see `_kill_then_reap`).

    `Popen.wait(timeout=...)` polls with sleeps of up to 50 ms, which a short planner run
    pays in full; a pidfd (Linux 5.3+) wakes us the moment the child exits.
    """
    try:
        fd = os.pidfd_open(proc.pid)
    except (AttributeError, OSError):  # not Linux, or an old kernel: the polling wait
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return False
        return True
    try:
        ready, _, _ = select.select([fd], [], [], timeout_s)
    finally:
        os.close(fd)
    return bool(ready)


def _wait(proc: subprocess.Popen[bytes], timeout_s: float | None) -> bool:
    """Wait for a registered child; True when it was killed on the timeout. Its group is
    killed on every way out, before the child is reaped."""
    pgid = proc.pid
    try:
        _register_group(pgid)
        if _REGISTRY.stop_signal:  # an interrupt came while we were starting it
            raise Interrupted(_REGISTRY.stop_signal)
        exited = _exited_within(proc, timeout_s)
        _kill_then_reap(proc)  # on a timeout, and whatever the child left in its group
        return not exited
    except BaseException:
        if proc.returncode is None:
            kill_group(pgid, signal.SIGTERM)
            _reap(proc, GRACE_S)
        raise
    finally:
        _unregister_group(pgid)


@contextlib.contextmanager
def temporary_folder(prefix: str = "unidomain-") -> Iterator[Path]:
    """A fresh folder under `$TMPDIR`, removed on exit, and by the watchdog if we are killed."""
    path = Path(tempfile.mkdtemp(prefix=prefix))
    with _REGISTRY.lock:
        _REGISTRY.dirs.add(path)
        _REGISTRY.tell(f"d {_hex(path)}\n")
    try:
        yield path
    finally:
        shutil.rmtree(path, ignore_errors=True)
        with _REGISTRY.lock:
            _REGISTRY.dirs.discard(path)
            _REGISTRY.tell(f"D {_hex(path)}\n")


@dataclass
class CaughtSignal:
    """The first signal a `forward_signals()` block caught (0: none)."""

    signum: int = 0


@contextlib.contextmanager
def forward_signals(
    signals: Sequence[int] = (signal.SIGINT, signal.SIGTERM),
) -> Iterator[CaughtSignal]:
    """Inside: SIGINT/SIGTERM are forwarded to every child group and raise `Interrupted`.

    Yields a `CaughtSignal` that still names the signal after the block, even when code
    inside turned the `Interrupted` into something else. Only the main thread can handle
    signals; elsewhere this does nothing.
    """
    caught = CaughtSignal()
    if threading.current_thread() is not threading.main_thread():
        yield caught
        return

    def handler(signum: int, _frame: FrameType | None) -> None:
        first = not _REGISTRY.stop_signal
        stop_all(signum)
        caught.signum = caught.signum or signum
        if first:  # a second signal only forwards: it must not break the cleanup under way
            raise Interrupted(signum)

    previous = {s: signal.getsignal(s) for s in signals}
    for s in signals:
        signal.signal(s, handler)
    try:
        yield caught
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
        clear_stop()
