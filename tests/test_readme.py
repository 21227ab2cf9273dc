"""The README runs as written: every bash and python block, in order, in a fresh folder.

The blocks of every section but Install and Test are joined into one bash script (python blocks
become `python - <<EOF` heredocs, so they share the shell's environment, as a reader's terminal
would). A line ending in `# exit N` must exit with N; every other command must succeed. The
script runs in a new temporary folder holding a copy of `data/` and a fresh HOME, so nothing a
block writes lands in the repository and no cache from an earlier run is seen.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
NOT_RUN = {"Install", "Test"}  # they install and test the package: the test's own setting
_EXIT = re.compile(r"^(?P<cmd>.*\S)\s+#\s*exit (?P<code>\d+)\s*$")


def _sections() -> list[tuple[str, str]]:
    parts = re.split(r"^## (.+)$", README, flags=re.M)
    return [(parts[i].strip(), parts[i + 1]) for i in range(1, len(parts), 2)]


def _section(title: str) -> str:
    for name, body in _sections():
        if name == title:
            return body
    raise AssertionError(f"README has no '## {title}' section")


def blocks() -> list[tuple[str, str, str]]:
    """(section, language, code) of every block that runs, in README order."""
    out = []
    for name, body in _sections():
        if name in NOT_RUN:
            continue
        for m in re.finditer(r"```(bash|python)\n(.*?)```", body, re.S):
            out.append((name, m.group(1), m.group(2)))
    return out


def _bash_lines(code: str) -> list[str]:
    lines = []
    for line in code.splitlines():
        m = _EXIT.match(line)
        if m and not line.lstrip().startswith("#"):
            cmd = m.group("cmd")
            want = m.group("code")
            lines.append(
                f'rc=0; {cmd} || rc=$?; [ "$rc" -eq {want} ] || '
                f'{{ echo "README: expected exit {want}, got $rc: {cmd!r}" >&2; exit 97; }}'
            )
        else:
            lines.append(line)
    return lines


def script() -> str:
    """The README as one bash script."""
    out = [
        "set -euo pipefail",
        "trap 'kill $(jobs -p) 2>/dev/null || true' EXIT",
    ]
    for i, (section, lang, code) in enumerate(blocks()):
        out.append(f"echo '>>> README block {i} ({section}, {lang})' >&2")
        if lang == "bash":
            out += _bash_lines(code)
        else:
            out += ["python - <<'README_PYTHON_BLOCK'", code.rstrip("\n"), "README_PYTHON_BLOCK"]
    return "\n".join(out) + "\n"


def test_install_and_test_commands_are_documented() -> None:
    assert 'pip install -e ".[dev]"' in _section("Install")
    assert "pytest -n 2" in _section("Test")
    ci = (ROOT / ".ci" / "run").read_text()
    assert 'pip install -e ".[dev]"' in ci and "pytest -n 2" in ci


def test_every_cli_command_has_a_readme_example() -> None:
    import typer.main

    from unidomain.cli import app

    group = typer.main.get_command(app)
    text = "\n".join(code for _, _, code in blocks())
    missing = [name for name in getattr(group, "commands", {}) if f"unidomain {name}" not in text]
    assert missing == [], f"commands without a README example that runs: {missing}"


def test_readme_runs_in_order_in_a_fresh_folder(tmp_path: Path) -> None:
    work = tmp_path / "work"
    work.mkdir()
    shutil.copytree(ROOT / "data", work / "data")
    home = tmp_path / "home"
    home.mkdir()
    env = {k: v for k, v in os.environ.items() if not k.startswith(("UNIDOMAIN_", "OPENAI_"))}
    env["HOME"] = str(home)
    env["XDG_CACHE_HOME"] = str(home / ".cache")
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    (tmp_path / "readme.sh").write_text(script(), encoding="utf-8")
    p = subprocess.run(
        ["bash", str(tmp_path / "readme.sh")],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    tail = (p.stdout[-3000:], p.stderr[-5000:])
    assert p.returncode == 0, tail
    assert "Traceback" not in p.stdout + p.stderr, tail
    # Nothing the README does writes into the repository's own data.
    assert not (work / "data" / "meta" / "ask").exists()


@pytest.mark.parametrize("lang", ["bash", "python"])
def test_readme_has_runnable_blocks(lang: str) -> None:
    assert any(b[1] == lang for b in blocks())


def test_readme_toml_settings_load(tmp_path: Path) -> None:
    from unidomain.llm.config import load_config

    (toml,) = re.findall(r"```toml\n(.*?)```", README, re.S)
    path = tmp_path / "unidomain.toml"
    path.write_text(toml, encoding="utf-8")
    config = load_config(path)
    assert config.base_url == "http://localhost:11434/v1" and config.call_deadline == 600
    assert config.for_stage("proposal").model == "gpt-4o"
