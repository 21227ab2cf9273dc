"""Batch pretraining: the 3-item manifest, real inputs, kill -9 and resume, fuse and unify."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest
from pretrain_testutil import (
    BROKEN_DOMAIN,
    FULL_DOMAIN,
    PICK_ONLY_DOMAIN,
    TESTS_WITH_INVALID,
    script_item,
    write_keyframes,
)

from shared_data import unless_present
from unidomain.llm.fakeserver import FakeOpenAIServer, client_for, fake_openai_server
from unidomain.llm.scripted import Reply
from unidomain.pretrain.batch import load_status, pretrain_batch
from unidomain.pretrain.config import PretrainConfig
from unidomain.pretrain.unify import unify_folder

DATA = Path(__file__).resolve().parents[2] / ".." / "shared" / "data"
MEDIA = DATA / "franka-control-media" / "docs" / "assets"
GIF = MEDIA / "keyboard-teleop-install-gear.gif"
POURING = MEDIA / "spacemouse-teleop-pouring.gif"
LIBERO = DATA / "libero-bddl" / "libero" / "libero" / "bddl_files" / "libero_goal"
CALVIN = DATA / "calvin" / "calvin_models" / "conf" / "annotations" / "new_playtable.yaml"
FAST = PretrainConfig(rounds=3, planner_time_s=2.0)


def _libero_instruction(name: str) -> str:
    text = (LIBERO / f"{name}.bddl").read_text()
    return text.split("(:language", 1)[1].split(")", 1)[0].strip()


def _calvin_instruction(task: str) -> str:
    for line in CALVIN.read_text().splitlines():
        if line.startswith(f"{task}:"):
            return line.split('["', 1)[1].split('"', 1)[0]
    raise AssertionError(task)


def _manifest(tmp: Path, rows: list[dict[str, str]]) -> Path:
    path = tmp / "manifest.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return path


def _env(server: FakeOpenAIServer, tmp: Path) -> dict[str, str]:
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith(("OPENAI_", "UNIDOMAIN_")) and k != "XDG_CACHE_HOME"
    }
    env.update(
        OPENAI_BASE_URL=server.base_url,
        UNIDOMAIN_CACHE_DIR=str(tmp / "cache"),
        UNIDOMAIN_LLM_BACKOFF_BASE="0.01",
        UNIDOMAIN_LLM_MODEL="fake-model",
    )
    return env


def _main(args: list[str], env: dict[str, str], monkeypatch: pytest.MonkeyPatch) -> int:
    for name in list(os.environ):
        if name.startswith(("OPENAI_", "UNIDOMAIN_")):
            monkeypatch.delenv(name)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    from unidomain.cli import main

    with pytest.raises(SystemExit) as info:
        main(args)
    return int(info.value.code or 0)


@unless_present(GIF, LIBERO)
def test_three_item_manifest_then_fuse_and_unify(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    cheese = _libero_instruction("put_the_cream_cheese_in_the_bowl")
    bowl = _libero_instruction("put_the_bowl_on_top_of_the_cabinet")
    block = _calvin_instruction("rotate_red_block_right")
    write_keyframes(tmp_path / "demo_c" / "keyframes", count=2)
    manifest = _manifest(
        tmp_path,
        [
            {"id": "demo_a", "instruction": cheese, "path": str(GIF)},
            {"id": "demo_b", "instruction": block, "path": str(POURING)},
            {"id": "demo_c", "instruction": bowl, "path": "demo_c/keyframes"},
        ],
    )
    out = tmp_path / "out"
    with fake_openai_server() as server:
        script_item(server, cheese, revision=PICK_ONLY_DOMAIN, refinement=FULL_DOMAIN)
        script_item(server, block, revision=BROKEN_DOMAIN, refinement=BROKEN_DOMAIN)
        script_item(server, bowl, tests=TESTS_WITH_INVALID)
        args = ["pretrain", str(manifest), "-o", str(out), "--rounds", "3", "--workers", "2"]
        env = {**_env(server, tmp_path), "UNIDOMAIN_LLM_MAX_CONCURRENCY": "1"}
        code = _main([*args, "--planner-time", "2", "--json"], env, monkeypatch)
        stages = Counter((r.prompt_id or "").split("/")[0] for r in server.chat_requests)
        assert all(r.stage and r.prompt_id for r in server.chat_requests)
        assert not server.shape_errors
        assert server.max_in_flight == 1  # two workers share one client's limit
    assert code == 1  # one item never passes
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == {"demo_a": "passed", "demo_b": "failed", "demo_c": "passed"}
    assert summary["pass_rate"] == pytest.approx(2 / 3, abs=1e-4)
    assert summary["failure_modes"]["missing_operator"] == 4
    # demo_b: the refinement returns the same broken domain, so round 3 would repeat round
    # 2's requests; the loop stops after round 2
    assert summary["failure_modes"]["syntax_error"] == 2
    assert summary["failure_modes"]["invalid_test"] == 2
    a = json.loads((out / "domains" / "demo_a" / "result.json").read_text())
    assert a["status"] == "passed" and a["rounds"] == 2 and a["score"] == 1.0
    b = json.loads((out / "failed" / "demo_b" / "result.json").read_text())
    assert b["status"] == "failed" and b["rounds"] == 2
    c = json.loads((out / "domains" / "demo_c" / "result.json").read_text())
    assert c["status"] == "passed" and c["invalid_tests"] == 2
    keyframes = len(list((out / "keyframes" / "demo_a" / "keyframes").glob("*.png")))
    assert keyframes >= 3  # the GIF's keyframes by the energy rule
    # proposals (one per transition), revision, test problems, refinement, verification; the
    # refined domain has the same vocabulary, so round 2 reuses round 1's tests (the same
    # request would get the same answer) instead of asking again
    assert stages["demo_a"] == (keyframes - 1) + 1 + 1 + 1 + 1
    assert json.loads((out / "summary.json").read_text())["llm"]["calls"] == summary["llm_calls"]
    config = json.loads((out / "config.json").read_text())
    assert config["pretrain"]["rounds"] == 3 and config["llm"]["model"] == "fake-model"

    fused = tmp_path / "fused"
    domains = sorted(str(p) for p in (out / "domains").iterdir())
    fuse_args = ["fuse", *domains, "-o", str(fused), "--embedder", "hash", "--no-png", "-q"]
    assert _main(fuse_args, {}, monkeypatch) == 0
    assert (fused / "domain.pddl").is_file()
    # The pretraining output folder itself: its passing domains only (demo_b failed).
    whole = tmp_path / "fused-whole"
    whole_args = ["fuse", str(out), "-o", str(whole), "--embedder", "hash", "--no-png", "-q"]
    assert _main(whole_args, {}, monkeypatch) == 0
    assert (whole / "domain.pddl").read_bytes() == (fused / "domain.pddl").read_bytes()
    assert "demo_b" not in (whole / "domain.meta.json").read_text()
    stats = unify_folder(out, tmp_path / "unified")
    assert stats["atomic_domains"] == 2 and stats["left_out"] == []
    assert stats["verbs"] == {"pick": 1, "place": 1}  # identical nodes merged
    assert "demo_b" not in (tmp_path / "unified" / "domain.meta.json").read_text()


def test_kill_mid_batch_and_resume(tmp_path: Path) -> None:
    instructions = [f"Put item {i} on the rack." for i in range(3)]
    rows = []
    for i, text in enumerate(instructions):
        write_keyframes(tmp_path / f"d{i}" / "keyframes")
        rows.append({"id": f"d{i}", "instruction": text, "path": f"d{i}"})
    manifest = _manifest(tmp_path, rows)
    out = tmp_path / "out"
    with fake_openai_server() as server:
        for text in instructions:
            server.add(
                Reply.answer(VERIFY_SLOW, delay_s=0.4),
                stage="verification",
                match=text,
                repeat_last=True,
            )
            script_item(server, text)
        cmd = [sys.executable, "-c", "from unidomain.cli import main; main()", "pretrain"]
        cmd += [str(manifest), "-o", str(out), "-q", "--planner-time", "2", "--tests", "3"]
        proc = subprocess.Popen(cmd, env=_env(server, tmp_path), start_new_session=True)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(load_status(out / "status.jsonl")) < 1:
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        before = load_status(out / "status.jsonl")
        assert 1 <= len(before) < 3
        asked_before = Counter((r.prompt_id or "").split("/")[0] for r in server.chat_requests)
        client = client_for(server, tmp_path / "cache")
        seen: list[tuple[str, int, int]] = []
        summary = pretrain_batch(
            manifest,
            out,
            PretrainConfig(tests=3, planner_time_s=2.0),
            client,
            progress=lambda label, done, total: seen.append((label, done, total)),
        )
        asked = Counter((r.prompt_id or "").split("/")[0] for r in server.chat_requests)
    assert summary.passed == 3 and summary.skipped == len(before)
    assert seen[-1] == ("passed 3 · failed 0 · running 0", 3, 3)
    assert any("running 1" in label for label, _, _ in seen)
    for item in before:
        assert asked[item] == asked_before[item]  # a finished item is never asked again
    lines = [json.loads(x) for x in (out / "status.jsonl").read_text().splitlines()]
    assert Counter(x["id"] for x in lines) == {f"d{i}": 1 for i in range(3)}
    assert not (out / ".work").exists()
    for i in range(3):
        assert (out / "domains" / f"d{i}" / "result.json").is_file()
    # A third run does nothing and asks nothing.
    with fake_openai_server() as idle:
        again = pretrain_batch(
            manifest, out, PretrainConfig(tests=3, planner_time_s=2.0), client_for(idle, tmp_path)
        )
        assert idle.chat_requests == [] and again.skipped == 3


VERIFY_SLOW = '{"valid": true, "violations": []}'


def test_bad_manifest_is_an_input_error(tmp_path: Path) -> None:
    from unidomain.errors import InputError

    path = tmp_path / "m.json"
    path.write_text('[{"id": "x", "path": "nowhere"}]')
    with pytest.raises(InputError, match="item 1: missing or empty instruction"):
        pretrain_batch(path, tmp_path / "out")
