"""A child's process group is killed before the child is reaped, never after (pid reuse)."""

from __future__ import annotations

import os
import sys

import pytest

import unidomain.processes as processes


def _unreaped(pid: int) -> bool:
    """Whether `pid` is our child that has not been reaped yet (alive or a zombie)."""
    try:
        os.waitid(os.P_PID, pid, os.WEXITED | os.WNOHANG | os.WNOWAIT)
    except ChildProcessError:
        return False
    return True


@pytest.mark.parametrize(
    ("code", "timeout_s"),
    [("pass", None), ("pass", 30.0), ("import time; time.sleep(30)", 0.5)],
    ids=["exits", "exits-before-timeout", "times-out"],
)
def test_group_is_killed_while_the_pid_is_still_ours(
    monkeypatch: pytest.MonkeyPatch, code: str, timeout_s: float | None
) -> None:
    # Killing a reaped child's group id can hit an unrelated process that reused the pid:
    # another test's translator died with exit -9 that way under load (pid_max 32768).
    kills: list[tuple[int, bool]] = []
    real = processes.kill_group

    def recording(pgid: int, sig: int = 9) -> None:
        kills.append((pgid, _unreaped(pgid)))
        real(pgid, sig)

    monkeypatch.setattr(processes, "kill_group", recording)
    done = processes.run_child([sys.executable, "-c", code], timeout_s=timeout_s)
    assert kills and all(unreaped for _, unreaped in kills), kills
    assert processes.live_groups() == []
    assert done.timed_out is (timeout_s == 0.5)
    assert not _unreaped(kills[0][0])  # and it is reaped in the end
