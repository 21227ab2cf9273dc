"""Regression tests of the hostile-user review: one (or more) per defect, named after it.

Each runs the real entry point in this process (`main(argv)`) with only the LLM settings the
test gives, and checks the exit code, the one-line message (file named, no traceback) and that
nothing was written where it must not be.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

from unidomain.cli import main
from unidomain.errors import InputError
from unidomain.files import MAX_JSON_DEPTH, loads_json, read_json, read_text_limited
from unidomain.inputs import lock_path, output_lock
from unidomain.testing.fakeserver import FakeOpenAIServer, fake_openai_server
from unidomain.testing.scripted import Reply

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"
TASK = DATA / "bench" / "Kitchen" / "kitchen_01"


def _cli(
    args: list[str],
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    **env: str,
) -> tuple[int, str, str]:
    for name in list(os.environ):
        if name.startswith(("OPENAI_", "UNIDOMAIN_")) or name == "XDG_CACHE_HOME":
            monkeypatch.delenv(name)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    with pytest.raises(SystemExit) as info:
        main(args)
    out = capsys.readouterr()
    code = info.value.code
    text = out.out + out.err
    assert "Traceback" not in text and "internal error" not in text, text
    return (code if isinstance(code, int) else 0), out.out, out.err


def _llm_env(server: FakeOpenAIServer, tmp: Path) -> dict[str, str]:
    return {
        "UNIDOMAIN_LLM_BASE_URL": server.base_url,
        "UNIDOMAIN_CACHE_DIR": str(tmp / "llm-cache"),
        "UNIDOMAIN_LLM_BACKOFF_BASE": "0.01",
        "UNIDOMAIN_LLM_MAX_ATTEMPTS": "2",
    }


def _meta(tmp: Path, with_meta: bool = True) -> Path:
    meta = tmp / "meta"
    meta.mkdir(parents=True)
    shutil.copy(DATA / "meta" / "domain.pddl", meta / "domain.pddl")
    if with_meta:
        shutil.copy(DATA / "meta" / "domain.meta.json", meta / "domain.meta.json")
    return meta


def _suite(tmp: Path, *tasks: tuple[str, str, dict[str, object]]) -> Path:
    """A suite of copies of kitchen_01 under tmp/suite/<class>/<folder>, task.json edited."""
    suite = tmp / "suite"
    for cls, folder, changes in tasks:
        dest = suite / cls / folder
        shutil.copytree(TASK, dest)
        info = json.loads((dest / "task.json").read_text())
        info.update(changes)
        (dest / "task.json").write_text(json.dumps(info))
    return suite


def _tree(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


# -- 2: an output folder that is, contains or lies inside an input ------------------------------


def test_fuse_output_inside_an_input_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    at = tmp_path / "at"
    shutil.copytree(DATA / "atomic", at)
    first = sorted(at.iterdir())[0]
    before = (first / "domain.pddl").read_bytes()
    inputs = [str(p) for p in sorted(at.iterdir())]
    code, _, err = _cli(["fuse", *inputs, "-o", str(first), "--no-png"], monkeypatch, capsys)
    assert code == 2 and f"{first}: is the input" in err
    assert (first / "domain.pddl").read_bytes() == before
    code, _, err = _cli(["unify", str(at), "-o", str(at)], monkeypatch, capsys)
    assert code == 2 and "is the input" in err
    code, _, err = _cli(["unify", str(at), "-o", str(first)], monkeypatch, capsys)
    assert code == 2 and "lies inside the input" in err
    assert not (at / "stats.json").exists() and not (first / "stats.json").exists()


# -- 3: task ids must be names ------------------------------------------------------------------


@pytest.mark.parametrize("bad_id", ["../../../../x/evil_eval", "/tmp/evil_abs", "a/b", ".."])
def test_task_id_that_is_a_path_is_refused(
    bad_id: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    suite = _suite(tmp_path, ("Kitchen", "k1", {"id": bad_id}))
    plans = tmp_path / "plans"
    plans.mkdir()
    out = tmp_path / "deep" / "er" / "out"
    code, _, err = _cli(
        ["eval", "--suite", str(suite), "--method", "unidomain", "-o", str(out)],
        monkeypatch,
        capsys,
    )
    assert code == 2 and "task.json: id" in err and "is not a name" in err
    assert not out.exists() and not (tmp_path / "x").exists()


# -- 4: duplicate task ids ----------------------------------------------------------------------


def test_duplicate_task_ids_name_both_folders(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    suite = _suite(tmp_path, ("Kitchen", "one", {}), ("Desktop", "two", {}))
    plans = tmp_path / "plans"
    plans.mkdir()
    code, _, err = _cli(["eval", "--suite", str(suite), "--plans", str(plans)], monkeypatch, capsys)
    assert code == 2 and "appears twice" in err
    assert str(suite / "Kitchen" / "one") in err and str(suite / "Desktop" / "two") in err


# -- 5: plan-batch rows whose path does not exist -------------------------------------------------


def test_plan_batch_missing_path_fails_with_no_such_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    manifest = tmp_path / "m.jsonl"
    manifest.write_text(json.dumps({"id": "t1", "instruction": "wipe it", "path": "nowhere"}))
    meta = _meta(tmp_path)
    for extra in (["--oracle"], []):
        with fake_openai_server() as server:
            server.add(
                "(define (problem p) (:domain meta) (:init) (:goal (and)))", repeat_last=True
            )
            out = tmp_path / f"out{len(extra)}"
            code, stdout, _ = _cli(
                ["plan-batch", str(manifest), str(meta), "-o", str(out), "--json", *extra],
                monkeypatch,
                capsys,
                **_llm_env(server, tmp_path),
            )
            assert server.chat_requests == []  # no model call for a task that is not there
        records = json.loads(stdout)
        assert code == 1 and records[0]["status"] == "failed"
        assert "no such folder" in records[0]["error"] and "gold problem" not in records[0]["error"]


# -- 6: a UTF-8 byte-order mark -------------------------------------------------------------------


def test_bom_in_plan_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    plan = tmp_path / "p.plan"
    # The reference plan of the task, written as skill calls, once plain and once with a BOM.
    from unidomain.bench.suite import read_task
    from unidomain.planner import solve

    task = read_task(TASK)
    res = solve(task.world, task.problem, "astar-lmcut")
    lines = [str(step) for step in res.plan.steps]
    for prefix in ("", "\ufeff"):
        plan.write_bytes((prefix + "\n".join(lines) + "\n").encode())
        code, out, err = _cli(["evaluate", str(TASK), str(plan), "--json"], monkeypatch, capsys)
        assert code == 0, (prefix, out, err)
        assert json.loads(out)["success"] is True


def test_bom_in_manifest_scene_text_and_pddl(tmp_path: Path) -> None:
    from unidomain.manifest import read_manifest
    from unidomain.pddl import read_domain

    m = tmp_path / "m.json"
    m.write_bytes(b"\xef\xbb\xbf" + b'[{"id": "a", "instruction": "x", "path": "."}]')
    assert [i.id for i in read_manifest(m)] == ["a"]
    scene = tmp_path / "scene.txt"
    scene.write_bytes("\ufeffa pot on the table".encode())
    assert read_text_limited(scene) == "a pot on the table"
    dom = tmp_path / "d.pddl"
    dom.write_bytes("\ufeff".encode() + (DATA / "meta" / "domain.pddl").read_bytes())
    assert read_domain(dom).name == read_domain(DATA / "meta" / "domain.pddl").name


# -- 9 and 25: empty or oversized instructions ---------------------------------------------------


@pytest.mark.parametrize("instruction", ["", "   \n\t "])
def test_empty_instruction_is_refused_before_any_call(
    instruction: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    meta = _meta(tmp_path)
    with fake_openai_server() as server:
        server.add("(define (problem p) (:domain meta) (:init) (:goal (and)))", repeat_last=True)
        code, _, err = _cli(
            ["plan", str(meta), "--instruction", instruction, "-o", str(tmp_path / "o")],
            monkeypatch,
            capsys,
            **_llm_env(server, tmp_path),
        )
        assert server.chat_requests == []
    assert code == 2 and "--instruction: is empty" in err
    assert not (tmp_path / "o").exists()


def test_instruction_over_the_size_limit_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    meta = _meta(tmp_path)
    args = ["plan", str(meta), "--problem", str(DATA / "demo" / "problem.pddl")]
    long = "move the corn " * 3000  # 42000 characters
    code, _, err = _cli(
        [*args, "--instruction", long, "-o", str(tmp_path / "o")], monkeypatch, capsys
    )
    assert code == 2 and "more than the limit of 20000" in err and "UNIDOMAIN_MAX_TEXT_CHARS" in err
    code, _, _ = _cli(
        [*args, "--instruction", long, "-o", str(tmp_path / "o2")],
        monkeypatch,
        capsys,
        UNIDOMAIN_MAX_TEXT_CHARS="50000",
    )
    assert code == 0
    scene = tmp_path / "scene.txt"
    scene.write_text("a pot " * 5000)
    code, _, err = _cli(
        [*args, "--instruction", "move it", "--scene-text", str(scene), "-o", str(tmp_path / "o3")],
        monkeypatch,
        capsys,
    )
    assert code == 2 and f"{scene}: 29999 characters, more than the limit" in err


# -- 11: fuse --judge llm against a failing server ----------------------------------------------

_A = """(define (domain a) (:requirements :strips :typing) (:types cup rack)
  (:predicates (on_rack ?c - cup ?r - rack) (holding ?c - cup) (free))
  (:action pick :parameters (?c - cup ?r - rack)
    :precondition (and (on_rack ?c ?r) (free))
    :effect (and (holding ?c) (not (on_rack ?c ?r)) (not (free)))))"""
_B = """(define (domain b) (:requirements :strips :typing) (:types cup rack)
  (:predicates (rack_supports ?r - rack ?c - cup) (grasped ?c - cup) (hand_empty))
  (:action take :parameters (?c - cup ?r - rack)
    :precondition (and (rack_supports ?r ?c) (hand_empty))
    :effect (and (grasped ?c) (not (rack_supports ?r ?c)) (not (hand_empty)))))"""


@pytest.mark.parametrize(
    "reply", [Reply(status=500), Reply(null_content=True), "null"], ids=["500", "null", "json-null"]
)
def test_llm_judge_server_failure_falls_back_to_structural(
    reply: Reply | str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    folders = []
    for ident, text in (("a", _A), ("b", _B)):
        folder = tmp_path / "atomic" / ident
        folder.mkdir(parents=True)
        (folder / "domain.pddl").write_text(text)
        folders.append(str(folder))
    with fake_openai_server() as server:
        server.add(reply, repeat_last=True)
        args = [*folders, "-o", str(tmp_path / "out"), "--judge", "llm", "--embedder", "hash"]
        code, out, err = _cli(
            ["fuse", *args, "--no-png", "--no-smoke-test", "--json", "-q"],
            monkeypatch,
            capsys,
            **_llm_env(server, tmp_path),
        )
        asked = len(server.chat_requests)
    assert code == 0, err
    assert asked >= 1
    summary = json.loads(out)
    tree = (tmp_path / "out" / "tree.json").read_text()
    if isinstance(reply, Reply):  # the call failed: a warning, the structural decision kept
        assert summary["llm"]["failed_calls"] >= 1
        assert "warning:" in err and "structural" in err
        assert "LLM call failed" in tree or "the call failed" in tree
    assert (tmp_path / "out" / "domain.pddl").is_file()


# -- 12: c* wrong -------------------------------------------------------------------------------


def test_plan_cheaper_than_optimal_cost_is_a_suite_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    info = json.loads((TASK / "task.json").read_text())
    suite = _suite(tmp_path, ("Kitchen", "k1", {"optimal_cost": info["optimal_cost"] + 3}))
    from unidomain.bench.suite import read_task
    from unidomain.planner import solve

    task = read_task(suite / "Kitchen" / "k1")
    res = solve(task.world, task.problem, "astar-lmcut")
    plans = tmp_path / "plans"
    plans.mkdir()
    (plans / f"{task.id}.plan").write_text("\n".join(str(s) for s in res.plan.steps) + "\n")
    code, _, err = _cli(["eval", "--suite", str(suite), "--plans", str(plans)], monkeypatch, capsys)
    assert code == 2 and "task.json: optimal_cost" in err and "is wrong" in err


def test_zero_optimal_cost_for_an_unmet_goal_is_refused(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    suite = _suite(tmp_path, ("Kitchen", "k1", {"optimal_cost": 0}))
    plans = tmp_path / "plans"
    plans.mkdir()
    code, _, err = _cli(["eval", "--suite", str(suite), "--plans", str(plans)], monkeypatch, capsys)
    assert code == 2 and "optimal_cost is 0 but the goal" in err


# -- 17: deeply nested JSON ----------------------------------------------------------------------


def test_deeply_nested_json_is_refused_everywhere(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    deep = "[" * 100_000
    manifest = tmp_path / "m.json"
    manifest.write_text(deep)
    meta = _meta(tmp_path)
    for args in (
        ["pretrain", str(manifest), "-o", str(tmp_path / "p"), "--llm", "off"],
        ["plan-batch", str(manifest), str(meta), "-o", str(tmp_path / "b"), "--oracle"],
        ["keyframes", str(manifest), "-o", str(tmp_path / "k")],
    ):
        code, _, err = _cli(args, monkeypatch, capsys)
        assert code == 2 and f"nested deeper than {MAX_JSON_DEPTH}" in err and "m.json" in err
    (meta / "domain.meta.json").write_text('{"operators": ' + "{" * 5000 + "}" * 5000 + "}")
    code, _, err = _cli(
        [
            "plan",
            str(meta),
            "--instruction",
            "x",
            "--problem",
            str(DATA / "demo" / "problem.pddl"),
            "-o",
            str(tmp_path / "o"),
        ],
        monkeypatch,
        capsys,
    )
    assert code == 2 and "domain.meta.json: JSON nested deeper" in err
    suite = _suite(tmp_path, ("Kitchen", "k1", {}))
    (suite / "Kitchen" / "k1" / "task.json").write_text('{"id": ' + "[" * 3000 + "]" * 3000 + "}")
    code, _, err = _cli(
        ["eval", "--suite", str(suite), "--plans", str(tmp_path)], monkeypatch, capsys
    )
    assert code == 2 and "task.json: JSON nested deeper" in err


def test_json_depth_check_keeps_strings_and_shallow_values() -> None:
    text = json.dumps({"a": "[[[[" * 100, "b": [[1, 2], {"c": "}}}"}]})
    assert loads_json(text, "x") == json.loads(text)
    with pytest.raises(InputError, match=r"x: line 3: JSON nested deeper than 3"):
        loads_json('{\n"a":\n [[[1]]]}', "x", max_depth=3)


# -- 18: decompression bombs --------------------------------------------------------------------


def _png(path: Path, side: int) -> Path:
    buffer = io.BytesIO()
    Image.new("L", (side, side)).save(buffer, "PNG")
    path.write_bytes(buffer.getvalue())
    return path


@pytest.mark.slow
def test_decompression_bomb_image_is_one_clear_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    meta = _meta(tmp_path)
    for side in (20000, 12000):
        image = _png(tmp_path / f"bomb{side}.png", side)
        with fake_openai_server() as server:
            for args in (
                [
                    "plan",
                    str(meta),
                    "--instruction",
                    "x",
                    "--image",
                    str(image),
                    "-o",
                    str(tmp_path / "o"),
                ],
                ["llm", "ask", "what is it", "--image", str(image)],
            ):
                code, _, err = _cli(args, monkeypatch, capsys, **_llm_env(server, tmp_path))
                assert code == 2, err
                assert err.count("\n") == 1 and f"{image}: image of" in err
                assert "megapixels" in err and "BytesIO" not in err and "Warning" not in err
            assert server.chat_requests == []


# -- 19: -o a file, checked before any work ------------------------------------------------------


def test_eval_output_file_is_refused_before_any_task_is_scored(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import unidomain.bench.runner as runner

    def never(*_a: object, **_k: object) -> None:
        raise AssertionError("eval did work before checking -o")

    monkeypatch.setattr(runner, "run_eval", never)
    file = tmp_path / "results.txt"
    file.write_text("keep me")
    for out in (file, file / "sub"):
        code, _, err = _cli(
            ["eval", "--suite", str(DATA / "bench"), "--plans", str(tmp_path), "-o", str(out)],
            monkeypatch,
            capsys,
        )
        assert code == 2 and str(out) in err
    assert file.read_text() == "keep me"


# -- 20: fuse --mode oneshot with an answer holding no PDDL --------------------------------------


def test_oneshot_answer_without_pddl_exits_2(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    with fake_openai_server() as server:
        server.add("I am sorry, I cannot merge these domains.", repeat_last=True)
        code, _, err = _cli(
            [
                "fuse",
                str(DATA / "atomic"),
                "-o",
                str(tmp_path / "o"),
                "--mode",
                "oneshot",
                "--no-png",
                "-q",
            ],
            monkeypatch,
            capsys,
            **_llm_env(server, tmp_path),
        )
    assert code == 2 and "one-shot merge answer holds no usable domain" in err


# -- 21: user strings are never rich markup -----------------------------------------------------


def test_brackets_in_user_strings_are_not_markup(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = _cli(["doctor"], monkeypatch, capsys, UNIDOMAIN_LLM_MODEL="[llm] [/x] [bold]m")
    assert code == 0 and "[llm] [/x] [bold]m" in out.replace("\n", "")
    frames = tmp_path / "in [red]"
    frames.mkdir()
    for i in range(12):
        Image.new("RGB", (16, 16), (i * 20, 0, 0)).save(frames / f"{i:03d}.png")
    monkeypatch.chdir(tmp_path)  # short paths: the table keeps each on one line
    code, out, err = _cli(["keyframes", frames.name, "-o", "o [/y]", "-q"], monkeypatch, capsys)
    assert code == 0, err
    assert "o [/y]/in_red" in out


# -- 22: text that is not UTF-8 ------------------------------------------------------------------


def test_non_utf8_scene_text_is_a_clear_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    meta = _meta(tmp_path)
    scene = tmp_path / "scene.txt"
    scene.write_bytes(b"a pot\non the table \xe9t\xe9\n")
    code, _, err = _cli(
        [
            "plan",
            str(meta),
            "--instruction",
            "x",
            "--scene-text",
            str(scene),
            "--problem",
            str(DATA / "demo" / "problem.pddl"),
            "-o",
            str(tmp_path / "o"),
        ],
        monkeypatch,
        capsys,
    )
    assert code == 2 and f"{scene}: line 2: not UTF-8 text" in err
    # In a batch, the row fails and the others go on.
    good, bad = tmp_path / "good", tmp_path / "bad"
    for folder in (good, bad):
        shutil.copytree(DATA / "demo", folder)
    (bad / "scene.txt").write_bytes(b"\xff\xfe bad")
    manifest = tmp_path / "m.jsonl"
    rows = [{"id": n, "instruction": "move the corn", "path": n} for n in ("bad", "good")]
    manifest.write_text("\n".join(json.dumps(r) for r in rows))
    code, out, _ = _cli(
        ["plan-batch", str(manifest), str(meta), "-o", str(tmp_path / "b"), "--oracle", "--json"],
        monkeypatch,
        capsys,
    )
    records = {r["id"]: r for r in json.loads(out)}
    assert code == 1 and "not UTF-8 text" in records["bad"]["error"]
    assert records["good"]["status"] == "solved"


# -- 23: one fuse run per output folder ----------------------------------------------------------


def test_concurrent_fuse_to_one_output_is_refused(tmp_path: Path) -> None:
    out = tmp_path / "meta"
    env = {k: v for k, v in os.environ.items() if not k.startswith("UNIDOMAIN_")}
    args = [sys.executable, "-m", "unidomain", "fuse", str(DATA / "atomic"), "-o", str(out)]
    args += ["--no-png", "--no-smoke-test", "--embedder", "hash", "-q", "--mode", "union"]
    with output_lock(out, "test holder"):  # a live run: this process
        p = subprocess.run(args, capture_output=True, text=True, env=env, timeout=120)
        assert p.returncode == 2, p.stderr
        assert f"pid {os.getpid()} on {socket.gethostname()}" in p.stderr
        assert "another run is writing this folder" in p.stderr
    assert not lock_path(out).exists()
    # A lock left by a process that is gone is taken over.
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"],
        capture_output=True,
        text=True,
        check=True,
    )
    stale = {"pid": int(dead.stdout), "host": socket.gethostname(), "since": 0, "command": "x"}
    lock_path(out).write_text(json.dumps(stale))
    p = subprocess.run(args, capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert (out / "domain.pddl").is_file() and not lock_path(out).exists()


# -- 24: secrets in base_url ----------------------------------------------------------------------


def test_secrets_in_base_url_are_redacted(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    url = "http://alice:hunter2pw@127.0.0.1:9/v1?api-key=SECRETQ123&x=1"
    for args in (["doctor", "--json"], ["doctor"], ["llm", "ask", "hi", "--json"]):
        _, out, err = _cli(
            args,
            monkeypatch,
            capsys,
            UNIDOMAIN_LLM_BASE_URL=url,
            UNIDOMAIN_CACHE_DIR=str(tmp_path / "c"),
            UNIDOMAIN_LLM_MAX_ATTEMPTS="1",
        )
        for secret in ("hunter2pw", "SECRETQ123", "alice:"):
            assert secret not in out + err, (args, out, err)
    from unidomain.llm.redact import redact

    assert (
        redact("GET https://bob:pw99zz@h/v1?token=abc123&a=2")
        == "GET https://***@h/v1?token=***&a=2"
    )


# -- 26: meta-domain without skill annotations ---------------------------------------------------


def test_meta_domain_without_meta_json_warns_no_skill_annotation(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    meta = _meta(tmp_path, with_meta=False)
    args = ["plan", str(meta), "--instruction", "move the corn", "--problem"]
    args += [str(DATA / "demo" / "problem.pddl"), "-o", str(tmp_path / "o")]
    code, out, err = _cli(args, monkeypatch, capsys)
    assert code == 0
    assert "warning:" in err and "no domain.meta.json" in err
    assert "(no skill annotation)" in out and "None(" not in out


def test_skill_annotation_naming_a_missing_parameter(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    meta = _meta(tmp_path)
    data = read_json(meta / "domain.meta.json")
    for info in data["operators"].values():
        if info.get("skill"):
            info["skill"]["object"] = "?nothing"
    (meta / "domain.meta.json").write_text(json.dumps(data))
    args = ["plan", str(meta), "--instruction", "move the corn", "--problem"]
    args += [str(DATA / "demo" / "problem.pddl"), "-o", str(tmp_path / "o")]
    code, out, err = _cli(args, monkeypatch, capsys)
    assert code == 0
    assert "the skill annotation's object ?nothing is not one of its parameters" in err
    assert "(no skill annotation)" in out and "None" not in out
