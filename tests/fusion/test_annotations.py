"""LLM grouping and skill annotation through the real client and the fake server."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fusion_testutil import atomic

from unidomain.domains.annotations import (
    LLMGrouper,
    LLMSkillAnnotator,
    ReportStatus,
    Source,
    annotate_meta,
    grouping_prompt,
    skills_prompt,
)
from unidomain.domains.grouping import HeuristicGrouper
from unidomain.domains.meta import Skill
from unidomain.domains.skills import HeuristicAnnotator

fakeserver = pytest.importorskip("unidomain.testing.fakeserver")

RACK = """(define (domain rack) (:requirements :strips :typing) (:types cup rack robot)
  (:predicates (hand_free ?r - robot) (holding ?r - robot ?c - cup)
               (on_rack ?c - cup ?r - rack) (hangable ?c - cup))
  (:action take :parameters (?g - robot ?c - cup ?k - rack)
    :precondition (and (hand_free ?g) (on_rack ?c ?k))
    :effect (and (holding ?g ?c) (not (hand_free ?g)) (not (on_rack ?c ?k))))
  (:action hang :parameters (?g - robot ?c - cup ?k - rack)
    :precondition (and (holding ?g ?c) (hangable ?c))
    :effect (and (on_rack ?c ?k) (hand_free ?g) (not (holding ?g ?c))))
  (:action tidy :parameters (?c - cup ?k - rack)
    :precondition (on_rack ?c ?k) :effect (not (hangable ?c))))"""
DRAWER = """(define (domain drawer) (:requirements :strips :typing) (:types drawer)
  (:predicates (opened ?d - drawer) (closed ?d - drawer))
  (:action pull_open :parameters (?d - drawer)
    :precondition (closed ?d) :effect (and (opened ?d) (not (closed ?d)))))"""

# What real models write: chatter, fences, a trailing comma, case and spelling liberties.
RACK_GROUPS = """Sure! Here is how I would group the predicates:

```json
{
  "groups": {
    "hand_free": "state",
    "holding": "state",
    "on_rack": "spatial",
    "hangable": "category",
    "Teleported": "state",
  }
}
```
Let me know if you need anything else."""
RACK_SKILLS = """I looked at each action in turn.
```json
{"operators": {
   "take": {"skill": "pick up", "object": "c", "target": "?k"},
   "hang": {"skill": "hang_up", "object": "?c", "target": "?k"},
   "tidy": {"skill": "wipe", "object": "?cup", "target": null}
}}
```"""
DRAWER_GROUPS_BROKEN = "The predicate opened is a state and closed is a state too."
DRAWER_GROUPS = '{"groups": {"opened": "state", "closed": "state or attribute"}}'
DRAWER_SKILLS = (
    'Answer: {"operators": {"PULL_OPEN": {"skill": "open", "object": "?d", '
    '"target": null, "why": "it opens the drawer"}}}'
)


def _script(server: object) -> None:
    server.add(RACK_GROUPS, stage="grouping", match=r'domain "rack"')  # type: ignore[attr-defined]
    server.add(
        RACK_SKILLS,
        stage="grouping.skills",  # type: ignore[attr-defined]
        match=r'domain "rack"',
    )
    server.add(
        DRAWER_GROUPS_BROKEN,
        DRAWER_GROUPS,  # type: ignore[attr-defined]
        stage="grouping",
        match=r'domain "drawer"',
    )
    server.add(
        DRAWER_SKILLS,
        stage="grouping.skills",  # type: ignore[attr-defined]
        match=r'domain "drawer"',
    )


def _annotate(client: object) -> tuple[LLMGrouper, LLMSkillAnnotator, dict[str, object]]:
    grouper = LLMGrouper(client)  # type: ignore[arg-type]
    annotator = LLMSkillAnnotator(client)  # type: ignore[arg-type]
    out: dict[str, object] = {}
    for ident, text in (("rack", RACK), ("drawer", DRAWER)):
        a = atomic(ident, text)
        out[ident] = annotate_meta(a.domain, a.meta, grouper, annotator).to_json()
    return grouper, annotator, out


def test_batched_answers_are_checked_item_by_item(tmp_path: Path) -> None:
    rack = atomic("rack", RACK).domain
    heuristic_groups = HeuristicGrouper().groups(rack)
    heuristic_skills = HeuristicAnnotator().skills(rack)
    with fakeserver.fake_openai_server() as server:
        _script(server)
        client = fakeserver.client_for(server, tmp_path / "cache")
        grouper, annotator, first = _annotate(client)
        client.close()
    # One call per domain and kind, plus one repair turn for the prose-only answer.
    assert len(server.chat_requests) == 2 * 2 + 1
    assert [r.stage for r in server.chat_requests].count("grouping") == 3
    groups = {r.domain: r for r in grouper.reports}
    skills = {r.domain: r for r in annotator.reports}

    # Valid items are taken, even where the heuristic says otherwise.
    rack_meta = first["rack"]
    assert rack_meta["predicates"]["hangable"]["group"] == "category"  # type: ignore[index]
    assert heuristic_groups["hangable"] == "affordance"
    assert groups["rack"].status is ReportStatus.OK and not groups["rack"].fallbacks
    assert any("teleported" in i.lower() and "not declared" in i for i in groups["rack"].ignored)
    take = rack_meta["operators"]["take"]["skill"]  # type: ignore[index]
    assert take == {"verb": "pick_up", "object": "?c", "target": "?k"}

    # An unknown skill and a parameter the operator lacks fall back, with the reason.
    why = {r.name: r for r in skills["rack"].fallbacks}
    assert set(why) == {"hang", "tidy"}
    assert "'hang_up' is not one of the 16" in why["hang"].reason
    assert "'?cup' is not a parameter of tidy" in why["tidy"].reason
    assert rack_meta["operators"]["hang"]["skill"] == Skill.to_json(heuristic_skills["hang"])  # type: ignore[arg-type,index]
    assert skills["rack"].status is ReportStatus.PARTIAL

    # The repaired grouping answer: a group outside the four falls back, the rest is taken.
    drawer = groups["drawer"]
    assert drawer.attempts == 2 and drawer.status is ReportStatus.PARTIAL
    (closed,) = drawer.fallbacks
    assert closed.name == "closed" and closed.source is Source.FALLBACK
    assert "'state or attribute' is not one of" in closed.reason
    assert skills["drawer"].status is ReportStatus.OK  # upper-case name matched, extra key ok
    assert first["drawer"]["operators"]["pull_open"]["skill"] == {  # type: ignore[index]
        "verb": "open",
        "object": "?d",
        "target": None,
    }

    # A replayed run asks the server nothing and gives the same metadata.
    with fakeserver.fake_openai_server() as replay_server:
        client = fakeserver.client_for(replay_server, tmp_path / "cache", cache_mode="replay")
        _, _, again = _annotate(client)
        client.close()
    assert replay_server.chat_requests == [] and again == first


def test_prompts_list_every_item_with_its_use() -> None:
    rack = atomic("rack", RACK).domain
    text = grouping_prompt(rack)
    assert "(hangable ?c - cup): needed by hang; made false by tidy" in text
    assert text.count("\n- (") == len(rack.predicates)
    text = skills_prompt(rack)
    assert "(:action tidy" in text and "pick_up, put_down, open" in text


def test_no_usable_answer_falls_back_everywhere(tmp_path: Path) -> None:
    with fakeserver.fake_openai_server() as server:
        server.add("I cannot help with that.", repeat_last=True)
        client = fakeserver.client_for(server, tmp_path / "cache", json_attempts=2)
        grouper = LLMGrouper(client)
        domain = atomic("drawer", DRAWER).domain
        groups = grouper.groups(domain)
        client.close()
    assert len(server.chat_requests) == 2
    assert groups == HeuristicGrouper().groups(domain)
    (report,) = grouper.reports
    assert report.status is ReportStatus.FAILED and len(report.fallbacks) == 2
    assert all(r.reason == "no usable answer" for r in report.fallbacks)
    assert json.dumps(report.to_json(), sort_keys=True)  # serializable for annotation.json


def test_heuristic_groups_table_words_are_not_affordances() -> None:
    dom = atomic(
        "t",
        """(define (domain t) (:requirements :strips :typing) (:types cup)
      (:predicates (on_table ?c - cup) (ontable ?c - cup) (graspable ?c - cup) (is_cup ?c - cup))
      (:action put :parameters (?c - cup) :precondition (graspable ?c)
        :effect (and (on_table ?c) (ontable ?c))))""",
    ).domain
    assert HeuristicGrouper().groups(dom) == {
        "on_table": "spatial",
        "ontable": "spatial",
        "graspable": "affordance",
        "is_cup": "category",
    }
