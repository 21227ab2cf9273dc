"""ISR-LLM, BoN-iVML and the w/o-fusion ablation end to end: scripted answers on the fake server."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest
from bench_testutil import META, ROOT

from unidomain.bench.methods import MethodSettings, get_method
from unidomain.bench.runner import run_eval
from unidomain.errors import InputError
from unidomain.llm.fakeserver import FakeOpenAIServer, client_for, fake_openai_server

ATOMIC = ROOT / "data" / "atomic"


@pytest.fixture
def server() -> Iterator[FakeOpenAIServer]:
    with fake_openai_server() as s:
        yield s


UNION_PEN = """Sure! Using the domain's predicates, the scene becomes:

```pddl
(define (problem pen_task)
  (:domain union)
  (:objects pen stapler - item green_drawer - drawer)
  (:init (drawer_is_shut green_drawer) (hand_free)
         (in_drawer pen green_drawer))
  (:goal (and (on_table pen))))
```
Let me know if anything should change."""


def test_no_fusion_refuses_oracle_grounding() -> None:
    with pytest.raises(InputError, match="oracle grounding is not possible"):
        get_method("unidomain-no-fusion", MethodSettings(meta_dir=META))


def test_no_fusion_plans_on_the_union(
    small_suite: Path, server: FakeOpenAIServer, tmp_path: Path
) -> None:
    server.add(UNION_PEN, stage="grounding", repeat_last=True)
    options = {"atomic_dirs": [ATOMIC]}
    with client_for(server, tmp_path / "cache") as client:
        settings = MethodSettings(grounding="llm", meta_dir=META, client=client, options=options)
        report = run_eval(
            small_suite, method="unidomain-no-fusion", settings=settings, only=["desktop_01"]
        )
    (result,) = report.tasks
    assert result.evaluation.success and result.evaluation.cost == 3, result.evaluation
    calls = [s["call"] for s in result.evaluation.steps]
    assert calls == ["open(green_drawer)", "pick_up(pen, green_drawer)", "put_down(pen)"]
    assert result.llm_calls == 2
    assert result.grounding is None  # the union's vocabulary is not the gold problem's
    seen = server.chat_requests
    assert [r.prompt_id for r in seen] == ["desktop_01/pass1", "desktop_01/pass2"]
    assert "drawer_is_shut" in seen[0].text  # the prompt shows the union's vocabulary
    assert "drawer_is_shut" not in (META / "domain.pddl").read_text()  # not the meta-domain
    assert report.label == "unidomain-no-fusion (llm grounding)"
