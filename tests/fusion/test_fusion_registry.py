"""Registries drive fusion: a judge added with one class and one line is offered and used."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from unidomain.errors import InputError
from unidomain.fusion.run import FuseConfig, run_fusion

ROOT = Path(__file__).resolve().parents[2]
ATOMIC = ROOT / "data" / "atomic"

# A judge that keeps everything apart: one class, registered with one line.
PLUGIN = textwrap.dedent(
    """
    from unidomain.fusion import judges
    from unidomain.fusion.judges import Decision, Verdict

    class NeverMerge:
        '''keeps every candidate pair apart (a test plugin)'''
        name = "never"

        def __init__(self, _llm):
            pass

        def judge_predicates(self, q):
            return Decision(Verdict.SEPARATE, True, self.name, "plugin says no")

        def judge_operators(self, q):
            return Decision(Verdict.SEPARATE, True, self.name, "plugin says no")

    judges.JUDGES.register("never", NeverMerge)

    from unidomain.cli import main
    main()
    """
)


def _cli(tmp_path: Path, *args: str) -> subprocess.CompletedProcess[str]:
    plugin = tmp_path / "with_plugin.py"
    plugin.write_text(PLUGIN, encoding="utf-8")
    env = {**os.environ, "COLUMNS": "200"}
    return subprocess.run(
        [sys.executable, str(plugin), *args], capture_output=True, text=True, timeout=300, env=env
    )


def test_a_registered_judge_appears_in_help_and_is_used(tmp_path: Path) -> None:
    helped = _cli(tmp_path, "fuse", "--help")
    assert helped.returncode == 0, helped.stderr
    text = " ".join(helped.stdout.replace("│", " ").split())
    assert "never (keeps every candidate pair apart (a test plugin))" in text
    two = [str(ATOMIC / "demo_01_pick_place_table"), str(ATOMIC / "demo_02_table_to_rack")]
    out = tmp_path / "out"
    p = _cli(
        tmp_path,
        "fuse",
        *two,
        "-o",
        str(out),
        "--judge",
        "never",
        "--embedder",
        "hash",
        "--no-png",
        "--no-smoke-test",
        "--json",
        "-q",
    )
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    assert summary["predicate_merges"] == 0 and summary["operator_merges"] == 0
    assert summary["decisions_by_judge"] == {
        "never": summary["predicate_questions"] + summary["operator_questions"]
    }
    tree = json.loads((out / "tree.json").read_text())
    reasons = {d["reason"] for n in tree["nodes"] for d in n["report"]["predicate_decisions"]}
    assert reasons == {"plugin says no"}


def test_an_unknown_judge_is_refused_before_any_work(tmp_path: Path) -> None:
    with pytest.raises(
        InputError, match=r"--judge: unknown judge 'nope' \(choose one of: structural, llm"
    ):
        run_fusion([tmp_path / "does-not-exist"], tmp_path / "out", FuseConfig(judge="nope"))
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("config", "message"),
    [
        (FuseConfig(mode="nope"), "--mode: unknown mode 'nope'"),
        (FuseConfig(annotate="nope"), "--annotate: unknown annotator 'nope'"),
        (FuseConfig(name="../../evil (x)"), "must be a PDDL name"),
        (FuseConfig(mode="none"), "--mode none needs --task"),
    ],
)
def test_bad_settings_fail_before_reading_inputs(
    tmp_path: Path, config: FuseConfig, message: str
) -> None:
    # The input does not exist: a setting error must come first.
    with pytest.raises(InputError, match=message.replace("(", r"\(")):
        run_fusion([tmp_path / "does-not-exist"], tmp_path / "out", config)


def test_an_output_that_is_a_file_is_refused_before_work(tmp_path: Path) -> None:
    target = tmp_path / "file"
    target.write_text("x")
    with pytest.raises(InputError, match="exists and is not a folder"):
        run_fusion([ATOMIC / "demo_01_pick_place_table"], target, FuseConfig(embedder="hash"))
    assert target.read_text() == "x"


@pytest.mark.parametrize(
    "config",
    [
        FuseConfig(judge="llm"),
        FuseConfig(judge="llm-only"),
        FuseConfig(annotate="llm"),
        FuseConfig(mode="oneshot"),
    ],
    ids=["judge-llm", "judge-llm-only", "annotate-llm", "oneshot"],
)
def test_a_missing_api_key_fails_before_any_domain_is_read(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, config: FuseConfig
) -> None:
    import unidomain.fusion.run as run_module
    from unidomain.errors import ConfigError

    for name in (
        "OPENAI_API_KEY",
        "OPENAI_BASE_URL",
        "UNIDOMAIN_LLM",
        "UNIDOMAIN_LLM_BASE_URL",
        "UNIDOMAIN_CONFIG",
    ):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("UNIDOMAIN_CACHE_DIR", str(tmp_path / "cache"))

    def no_work(_paths: object) -> None:
        raise AssertionError("domains were read before the configuration was checked")

    monkeypatch.setattr(run_module, "load_all", no_work)
    with pytest.raises(ConfigError, match="no API key"):
        run_fusion([ATOMIC], tmp_path / "out", config)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("k", [1, 2, 3, 4])
def test_retrieve_k_is_a_limit_and_never_a_magic_value(k: int) -> None:
    from unidomain.fusion.retrieval import run_retrieval

    res, paths = run_retrieval(
        [ATOMIC], "put things in a drawer", "manual", k=k, threshold=0.0, embedder="hash"
    )
    assert len(paths) == k == len(res.domains)
    unlimited, _ = run_retrieval(
        [ATOMIC], "put things in a drawer", "manual", threshold=0.0, embedder="hash"
    )
    assert len(unlimited.domains) == 42


def test_the_settings_file_is_the_one_given_to_fusion(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from unidomain.errors import ConfigError

    for name in ("OPENAI_API_KEY", "OPENAI_BASE_URL", "UNIDOMAIN_LLM_BASE_URL", "UNIDOMAIN_CONFIG"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setenv("UNIDOMAIN_CACHE_DIR", str(tmp_path / "cache"))
    settings = tmp_path / "settings.toml"
    settings.write_text('[llm]\nbase_url = "https://models.example.invalid/v1"\n')
    config = FuseConfig(judge="llm", llm_config_file=settings)
    with pytest.raises(ConfigError, match=r"no API key for https://models\.example\.invalid/v1"):
        run_fusion([ATOMIC], tmp_path / "out", config)
    with pytest.raises(InputError, match="no such file"):
        run_fusion([ATOMIC], tmp_path / "out", FuseConfig(llm_config_file=tmp_path / "nope"))
