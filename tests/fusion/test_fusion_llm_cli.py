"""The one-shot LLM merge ablation and `fuse --annotate llm`, against the fake server."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from fusion_testutil import ROOT, atomic

from unidomain.domains.grouping import HeuristicGrouper
from unidomain.errors import InputError
from unidomain.fusion.ablations import one_shot
from unidomain.pddl.checks import check_domain
from unidomain.pddl.diagnostics import has_errors

fakeserver = pytest.importorskip("unidomain.testing.fakeserver")

PICK = """(define (domain pick) (:requirements :strips :typing) (:types cup)
  (:predicates (hand_free) (holding ?c - cup) (on_table ?c - cup))
  (:action pick_up :parameters (?c - cup)
    :precondition (and (hand_free) (on_table ?c))
    :effect (and (holding ?c) (not (hand_free)) (not (on_table ?c)))))"""
PLACE = """(define (domain place) (:requirements :strips :typing) (:types cup)
  (:predicates (handempty) (grasping ?m - cup) (ontable ?m - cup))
  (:action put_down :parameters (?m - cup)
    :precondition (grasping ?m)
    :effect (and (ontable ?m) (handempty) (not (grasping ?m)))))"""
MERGED = """(define (domain merged)
  (:requirements :strips :typing)
  (:types cup)
  (:predicates (hand_free) (holding ?c - cup) (on_table ?c - cup))
  (:action pick_up :parameters (?c - cup)
    :precondition (and (hand_free) (on_table ?c))
    :effect (and (holding ?c) (not (hand_free)) (not (on_table ?c))))
  (:action put_down :parameters (?c - cup)
    :precondition (holding ?c)
    :effect (and (on_table ?c) (hand_free) (not (holding ?c)))))"""
ONESHOT_ANSWER = (
    "Both models describe the same table-top world: handempty is hand_free, "
    "grasping is holding and ontable is on_table.\n\n"
    f"```pddl\n{MERGED}\n```\n\nI kept the names of the first model."
)
# The second action uses a variable it never declares.
BROKEN_ANSWER = (
    "Here it is:\n```pddl\n" + MERGED.replace("(holding ?c)\n", "(holding ?z)\n", 1) + "\n```"
)


def test_one_shot_answer_in_prose_and_fence_is_checked(tmp_path: Path) -> None:
    atomics = [atomic("place", PLACE), atomic("pick", PICK)]
    with fakeserver.fake_openai_server() as server:
        server.add(ONESHOT_ANSWER, stage="fusion_judge")
        server.add(BROKEN_ANSWER, stage="fusion_judge")
        with fakeserver.client_for(server, tmp_path / "cache") as client:
            domain, meta = one_shot(atomics, client, "oneshot")
        # A fresh cache, so that the same prompt reaches the server again.
        with (
            fakeserver.client_for(server, tmp_path / "cache2") as client,
            pytest.raises(InputError, match=r"not a usable domain.*'\?z'.*put_down"),
        ):
            one_shot(atomics, client, "other")
    (request, _) = server.chat_requests
    # Both domains went into one prompt, sorted by id.
    assert request.text.index("; pick") < request.text.index("; place")
    assert "(grasping ?m - cup)" in request.text
    assert not has_errors(check_domain(domain)) and domain.name == "oneshot"
    assert set(domain.predicates) == {"hand_free", "holding", "on_table"}
    assert set(domain.operators) == {"pick_up", "put_down"}
    assert meta.operators["put_down"].skill is not None
    assert meta.operators["put_down"].skill.verb == "put_down"


def _write_atomics(tmp_path: Path) -> list[str]:
    folders = []
    for ident, text in (("pick", PICK), ("place", PLACE)):
        folder = tmp_path / "atomic" / ident
        folder.mkdir(parents=True)
        (folder / "domain.pddl").write_text(text)
        folders.append(str(folder))
    return folders


def _fuse(server: object, tmp_path: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith("UNIDOMAIN_") and k != "OPENAI_API_KEY"
    }
    env.update(
        {
            "UNIDOMAIN_LLM_BASE_URL": server.base_url,  # type: ignore[attr-defined]
            "UNIDOMAIN_CACHE_DIR": str(tmp_path / "llm-cache"),
            "UNIDOMAIN_LLM_BACKOFF_BASE": "0.01",
            "UNIDOMAIN_LLM_MAX_ATTEMPTS": "2",
        }
    )
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "unidomain",
            "fuse",
            *args,
            "--embedder",
            "hash",
            "--no-png",
            "--no-smoke-test",
            "--json",
        ],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_cli_oneshot_broken_answer_writes_nothing(tmp_path: Path) -> None:
    folders = _write_atomics(tmp_path)
    out = tmp_path / "out"
    with fakeserver.fake_openai_server() as server:
        server.add(BROKEN_ANSWER, stage="fusion_judge")
        p = _fuse(server, tmp_path, *folders, "-o", str(out), "--mode", "oneshot")
    assert p.returncode == 2 and "Traceback" not in p.stderr, p.stderr
    assert "one-shot merge answer is not a usable domain" in p.stderr
    lines = p.stderr.strip().splitlines()
    assert [ln for ln in lines if not ln.startswith("fuse: ")] == [lines[-1]]
    assert not (out / "domain.pddl").exists() and not (out / "domain.meta.json").exists()


def test_cli_fuse_annotate_llm(tmp_path: Path) -> None:
    folders = _write_atomics(tmp_path)
    out = tmp_path / "out"
    groups = (
        '```json\n{"groups": {"hand_free": "state", "holding": "state", '
        '"on_table": "affordance",}}\n```'
    )
    skills = (
        'Sure.\n{"operators": {"pick_up": {"skill": "pick_up", "object": "?c", '
        '"target": null}, "put_down": {"skill": "drop", "object": "?c", "target": null}}}'
    )
    with fakeserver.fake_openai_server() as server:
        server.add(groups, stage="grouping")
        server.add(skills, stage="grouping.skills")
        p = _fuse(server, tmp_path, *folders, "-o", str(out), "--annotate", "llm")
        assert p.returncode == 0, p.stderr
        assert len(server.chat_requests) == 2  # one meta-domain: one call per kind
        summary = json.loads(p.stdout)
        assert summary["annotation"]["groups"] == {"status": "ok", "from_llm": 3, "fallbacks": 0}
        assert summary["annotation"]["skills"]["fallbacks"] == 1
        meta = json.loads((out / "domain.meta.json").read_text())
        # The (odd) valid group is the model's; the invalid skill kept the heuristic value.
        assert meta["predicates"]["on_table"]["group"] == "affordance"
        assert meta["operators"]["put_down"]["skill"]["verb"] == "put_down"
        assert meta["predicates"]["on_table"]["sources"] == ["pick/on_table", "place/ontable"]
        report = json.loads((out / "annotation.json").read_text())
        (put,) = [i for r in report["reports"] for i in r["items"] if i["source"] == "fallback"]
        assert put["name"] == "put_down" and "'drop' is not one of the 16" in put["reason"]

        # The default annotator needs no model, restores the heuristic metadata and drops the
        # report of the earlier run.
        p = _fuse(server, tmp_path, *folders, "-o", str(out))
        assert p.returncode == 0, p.stderr
        assert len(server.chat_requests) == 2
    meta = json.loads((out / "domain.meta.json").read_text())
    heuristic = HeuristicGrouper().groups(atomic("pick", PICK).domain)["on_table"]
    assert meta["predicates"]["on_table"]["group"] == heuristic != "affordance"
    assert not (out / "annotation.json").exists()
