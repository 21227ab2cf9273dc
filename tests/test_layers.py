"""The layer contract: stages import downward only; a back-import anywhere in src/ fails here.

Layers, bottom up: the base modules (errors, files, inputs, images, console, registry, ...);
pddl / llm / planner (with testing, the doubles of the llm layer; executors, which run batches
under one llm budget; and doctor, whose sections they register); domains; embeddings (text
vectors of PDDL names, for retrieval and fusion); keyframes; pretrain; fusion; online; bench;
the CLI (cli.py and every `commands.py`). `viz` and `prompts` are leaves: any layer may use
them, and they use only the data layers below (base, pddl, domains).
Every import counts, also one inside a function or under TYPE_CHECKING.
"""

from __future__ import annotations

import ast
import shutil
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "unidomain"

BASE = frozenset({"__init__", "console", "errors", "files", "manifest", "processes", "registry"})
BASE |= {"images", "inputs", "status"}
LEAVES = frozenset({"viz", "prompts"})
ORDER = (
    ("base",),
    ("pddl", "llm", "planner", "testing", "doctor", "executors"),
    ("domains",),
    ("embeddings",),
    ("keyframes",),
    ("pretrain",),
    ("fusion",),
    ("online",),
    ("bench",),
    ("cli",),
)
RANK = {layer: i for i, group in enumerate(ORDER) for layer in group}
CLI_MODULES = frozenset({"cli", "__main__"})


def layer_of(module: str) -> str:
    """The layer of a module path such as `unidomain.fusion.merge`."""
    parts = module.split(".")
    if parts[0] != "unidomain":
        raise ValueError(module)
    if len(parts) == 1:
        return "base"
    top = parts[1]
    if parts[-1] == "commands" or top in CLI_MODULES:
        return "cli"
    if top in BASE or top.startswith("__"):  # `from unidomain import __version__`
        return "base"
    return top


def allowed(src: str, dst: str) -> bool:
    """Whether a module of layer `src` may import one of layer `dst`."""
    if dst in LEAVES:
        return True
    if src in LEAVES:
        return RANK[dst] <= RANK["domains"]
    return RANK[dst] <= RANK[src]


def imports(root: Path) -> list[tuple[str, str, int]]:
    """(module, imported unidomain module, line) for every import under `root` (the package)."""
    out = []
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root.parent).with_suffix("")
        parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
        module = ".".join(parts)
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for node in ast.walk(tree):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                if node.level:
                    base = parts[: len(parts) - node.level + (rel.name == "__init__")]
                    names = [".".join((*base, node.module))]
                else:
                    names = [node.module]
                # the imported names: a submodule (`from unidomain.fusion import commands`)
                # decides the layer; a class or function lands in its module's layer anyway
                names = [f"{names[0]}.{a.name}" for a in node.names]
            out += [(module, n, node.lineno) for n in names if n.split(".")[0] == "unidomain"]
    return out


def back_imports(root: Path) -> list[str]:
    """Every import under `root` that goes up the layers, as `module:line -> imported`."""
    found = []
    for module, target, line in imports(root):
        if target == "unidomain":
            continue
        src, dst = layer_of(module), layer_of(target)
        if src not in RANK and src not in LEAVES:
            found.append(f"{module}:{line}: unknown layer {src!r}")
        elif dst not in RANK and dst not in LEAVES:
            found.append(f"{module}:{line} -> {target}: unknown layer {dst!r}")
        elif not allowed(src, dst):
            found.append(f"{module}:{line} -> {target} ({src} may not import {dst})")
    return sorted(set(found))


def test_layers_import_downward_only() -> None:
    assert back_imports(SRC) == []


def test_a_planted_back_import_fails(tmp_path: Path) -> None:
    """The contract catches a back-import: pddl importing fusion, in a copy of the package."""
    copy = tmp_path / "unidomain"
    shutil.copytree(SRC, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert back_imports(copy) == []
    target = copy / "pddl" / "model.py"
    target.write_text(
        target.read_text() + "\n\ndef _late() -> None:\n    from unidomain.fusion import merge\n"
    )
    found = back_imports(copy)
    assert len(found) == 1 and "unidomain.pddl.model" in found[0]
    assert "pddl may not import fusion" in found[0]


def test_rules_on_a_synthetic_graph(tmp_path: Path) -> None:
    """Each rule on its own: downward and same-layer imports pass, upward and leaf-to-stage
    imports fail, the CLI may import anything, nothing imports the CLI."""
    pkg = tmp_path / "unidomain"
    files = {
        "errors.py": "",
        "pddl/__init__.py": "",
        "pddl/model.py": "from unidomain.errors import X\n",
        "domains/__init__.py": "from unidomain.pddl import model\n",
        "fusion/__init__.py": "",
        "fusion/merge.py": "from unidomain.domains import x\nfrom . import other\n",
        "fusion/other.py": "from unidomain.viz import plot\n",
        "fusion/commands.py": "from unidomain.bench import report\n",
        "online/up.py": "import unidomain.bench.report\n",
        "bench/__init__.py": "",
        "bench/report.py": "from ..fusion import merge\nfrom unidomain.fusion import commands\n",
        "viz/__init__.py": "",
        "viz/plot.py": "from unidomain.domains import x\nfrom unidomain.fusion import merge\n",
    }
    for rel, text in files.items():
        (pkg / rel).parent.mkdir(parents=True, exist_ok=True)
        (pkg / rel).write_text(text)
    found = back_imports(pkg)
    assert found == [
        "unidomain.bench.report:2 -> unidomain.fusion.commands (bench may not import cli)",
        "unidomain.online.up:1 -> unidomain.bench.report (online may not import bench)",
        "unidomain.viz.plot:2 -> unidomain.fusion.merge (viz may not import fusion)",
    ]
