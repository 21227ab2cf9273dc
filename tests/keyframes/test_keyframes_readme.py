"""docs/keyframes.md: its commands run on the shipped data and behave as documented."""

from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
from pathlib import Path

from kf_testutil import ROOT


def _commands() -> list[str]:
    page = (ROOT / "docs" / "keyframes.md").read_text()
    blocks = re.findall(r"```bash\n(.*?)```", page, re.S)
    lines = [line.strip() for block in blocks for line in block.splitlines()]
    return [line for line in lines if line.startswith("unidomain keyframes ")]


def test_readme_keyframes_commands_run(tmp_path: Path) -> None:
    commands = _commands()
    assert commands
    for number, command in enumerate(commands):
        args = shlex.split(command)[1:]
        if "-o" in args:  # write into the test's folder, not where the page says
            args[args.index("-o") + 1] = str(tmp_path / f"out{number}")
        proc = subprocess.run(
            [sys.executable, "-m", "unidomain", *args, "--quiet"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert proc.returncode == 0, (command, proc.stderr[-2000:])
        assert "Traceback" not in proc.stderr
        if "--json" in args:
            for item in json.loads(proc.stdout):
                assert item["status"] == "done"
                assert Path(item["energy"]).is_file()
