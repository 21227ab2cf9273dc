"""Fixtures of the explorer tests: each stage's output made once per session."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from explore_testutil import DATA, paper_domain, run_cli

from unidomain.viz.explore import ExploreResult, build_site


@pytest.fixture(scope="session")
def demo_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """`unidomain demo -o DIR`: a planning run on the shipped meta-domain."""
    out = tmp_path_factory.mktemp("demo") / "run"
    res = run_cli("demo", "-o", str(out))
    assert res.returncode == 0, res.stderr
    return out


@pytest.fixture(scope="session")
def eval_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """`unidomain eval` of two tasks (one fails at a step, one succeeds), each its own folder."""
    root = tmp_path_factory.mktemp("eval")
    for task in ("blocks_01", "desktop_01"):
        res = run_cli(
            "eval", "--suite", str(DATA / "bench"), "--method", "unidomain", "--meta",
            str(DATA / "meta"), "--only", task, "-o", str(root / task),
        )  # fmt: skip
        assert res.returncode == 0, res.stderr
    return root


@pytest.fixture(scope="session")
def pretrain_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """`unidomain pretrain` of the shipped example manifest on its scripted answers."""
    out = tmp_path_factory.mktemp("pretrain") / "run"
    ex = DATA / "examples" / "pretrain"
    res = run_cli(
        "pretrain", str(ex / "manifest.jsonl"), "-o", str(out),
        "--llm", f"scripted:{ex / 'script.json'}", "--rounds", "3", "-q",
    )  # fmt: skip
    assert res.returncode in (0, 1), res.stderr
    return out


@pytest.fixture(scope="session")
def paper_size(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The generated paper-size unified domain (3,137 operators, 2,875 predicates)."""
    return paper_domain(tmp_path_factory.mktemp("paper") / "paper_size")


@pytest.fixture(scope="session")
def paper_site(paper_size: Path, tmp_path_factory: pytest.TempPathFactory) -> ExploreResult:
    """The paper-size domain's explorer page, written once."""
    return build_site(paper_size, tmp_path_factory.mktemp("paper-site"))
