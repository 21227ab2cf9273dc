"""`unidomain --help` is cheap: it imports no stage and no heavy library; its table is true."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from unidomain.cli import COMMAND_MODULES, COMMANDS, load_module_commands

STAGES = ("pddl", "planner", "llm", "domains", "keyframes", "pretrain", "fusion", "online")
STAGES += ("bench", "viz", "prompts")
HEAVY = ("numpy", "matplotlib", "torch", "PIL", "av", "openai", "networkx", "pydantic", "rich")

PROBE = """
import json, sys
from unidomain.cli import main
sys.argv = ["unidomain", *sys.argv[1:]]
try:
    main(sys.argv[1:])
except SystemExit:
    pass
sys.stdout.flush()
sys.stderr.flush()
print("MODULES " + json.dumps(sorted(sys.modules)), file=sys.stderr)
"""


def _modules_after(*args: str) -> tuple[str, list[str]]:
    p = subprocess.run(
        [sys.executable, "-c", PROBE, *args], capture_output=True, text=True, timeout=120
    )
    *text, modules = p.stderr.strip().splitlines()
    assert modules.startswith("MODULES "), p.stderr
    return p.stdout + "\n".join(text), json.loads(modules.removeprefix("MODULES "))


@pytest.mark.parametrize("args", [("--help",), ()], ids=["--help", "no arguments"])
def test_top_level_help_imports_no_stage_and_no_heavy_library(args: tuple[str, ...]) -> None:
    out, modules = _modules_after(*args)
    assert "fuse" in out and "Commands" in out
    stages = [m for m in modules if m.split(".")[:2] in [["unidomain", s] for s in STAGES]]
    heavy = [m for m in modules if m.split(".")[0] in HEAVY]
    assert stages == [] and heavy == [], (stages, heavy)


def test_a_command_imports_its_own_stage_only() -> None:
    out, modules = _modules_after("check", "--help")
    assert "Usage: unidomain check" in out
    assert "unidomain.pddl.commands" in modules
    assert not [m for m in modules if m.startswith(("unidomain.fusion", "unidomain.online"))]


def test_the_command_table_matches_every_command() -> None:
    registered: dict[str, str] = {}
    for module in COMMAND_MODULES:
        for name, cmd in load_module_commands(module).items():
            registered[name] = module
            assert name in COMMANDS, f"{module} adds '{name}', missing from cli.COMMANDS"
            want = COMMANDS[name][1]
            assert cmd.get_short_help_str(limit=1000) == want, name
    assert {n: m for n, (m, _) in COMMANDS.items()} == registered
