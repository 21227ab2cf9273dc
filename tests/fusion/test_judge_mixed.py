"""The `--judge llm` cascade asks only about pairs whose structural evidence is mixed."""

from __future__ import annotations

from fusion_testutil import atomic
from test_llm_judge import A, B

from unidomain.fusion.embeddings import HashEmbedder
from unidomain.fusion.judges import (
    JUDGES,
    CascadeJudge,
    Decision,
    OperatorQuestion,
    PredicateQuestion,
    StructuralJudge,
    Verdict,
)
from unidomain.fusion.merge import FusionConfig, fuse_pair
from unidomain.fusion.tree import leaf_of

# Two unused predicates with unrelated names: uncertain, but nothing speaks for merging them.
A2 = A.replace("(hand_free)", "(hand_free) (dirty ?c - cup)", 1)
B2 = B.replace("(handempty)", "(handempty) (sparkling ?c - cup)", 1)


class Recorder:
    """A second judge that records what it is asked and always keeps pairs apart."""

    name = "recorder"

    def __init__(self) -> None:
        self.asked: list[tuple[str, str]] = []

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        self.asked.append((q.left.name, q.right.name))
        return Decision(Verdict.SEPARATE, False, self.name, "asked")

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        self.asked.append((q.left.name, q.right.name))
        return Decision(Verdict.SEPARATE, False, self.name, "asked")


def _fuse(mixed_only: bool) -> tuple[CascadeJudge, Recorder, list[dict[str, object]]]:
    rec = Recorder()
    judge = CascadeJudge(StructuralJudge(), rec, mixed_only=mixed_only)
    _, report = fuse_pair(
        leaf_of(atomic("a", A2)),
        leaf_of(atomic("b", B2)),
        judge,
        HashEmbedder(),
        FusionConfig(),
        "m",
    )
    return judge, rec, report.predicate_decisions


def test_one_sided_pairs_are_kept_apart_without_a_call() -> None:
    old, old_rec, _ = _fuse(False)
    new, new_rec, decisions = _fuse(True)
    assert ("dirty", "sparkling") in old_rec.asked
    assert ("dirty", "sparkling") not in new_rec.asked
    # The converse-named pair (on_rack / rack_supports) has evidence both ways: still asked.
    assert ("on_rack", "rack_supports") in new_rec.asked
    assert new.counts() == {
        "decided_structurally": old.decided_first,
        "skipped_one_sided": 1,
        "asked": old.passed_on - 1,
        "unusable_answers": 0,
        "lookalikes_asked": 0,  # default mode: no look-alike questions
    }
    (skipped,) = [d for d in decisions if d["left"] == "dirty"]
    assert skipped["judge"] == "structural" and skipped["verdict"] == "separate"
    assert "one-sided evidence, not asked; against: names share no concept" in str(
        skipped["reason"]
    )


def test_registry_cascade_asks_mixed_pairs_only() -> None:
    class Source:
        def client(self) -> object:
            return object()

    judge = JUDGES["llm"](Source())
    assert isinstance(judge, CascadeJudge) and judge.mixed_only
