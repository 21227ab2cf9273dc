"""LLM predicate grouping and skill annotation: one batched call per domain, per-item fallback.

Each answer is checked item by item. A group outside the four, a skill outside the 16, a
parameter the operator does not have, or an item the answer leaves out is never written: that
item takes the fallback annotator's value (the offline heuristic unless told otherwise) and the
reason is recorded. Names the answer invents are recorded and ignored.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel

from unidomain.domains.grouping import Grouper, HeuristicGrouper
from unidomain.domains.meta import GROUPS, SKILLS, DomainMeta, OperatorInfo, PredicateInfo, Skill
from unidomain.domains.skills import HeuristicAnnotator, SkillAnnotator
from unidomain.llm.errors import StructuredOutputError
from unidomain.llm.structured import StructuredLLM
from unidomain.pddl.model import Domain, Operator
from unidomain.pddl.writer import operator_text, predicate_text
from unidomain.prompts import load_prompt


class Source(str, enum.Enum):
    """Where an item's annotation came from."""

    LLM = "llm"
    FALLBACK = "fallback"


class ReportStatus(str, enum.Enum):
    """How much of one domain's answer was usable."""

    OK = "ok"  # every item from the model
    PARTIAL = "partial"  # some items fell back
    FAILED = "failed"  # no usable answer: every item fell back
    EMPTY = "empty"  # nothing to annotate, no call made


@dataclass(frozen=True)
class ItemRecord:
    """One predicate's group or one operator's skill, where it came from and why."""

    name: str
    source: Source
    value: Any
    reason: str = ""

    def to_json(self) -> dict[str, Any]:
        """JSON form (the reason only for fallbacks)."""
        out: dict[str, Any] = {"name": self.name, "source": self.source.value, "value": self.value}
        if self.reason:
            out["reason"] = self.reason
        return out


@dataclass
class AnnotationReport:
    """What one batched call for one domain gave: per-item records and ignored names."""

    kind: str  # "groups" or "skills"
    domain: str
    status: ReportStatus = ReportStatus.OK
    items: list[ItemRecord] = field(default_factory=list)
    ignored: list[str] = field(default_factory=list)
    attempts: int = 0

    @property
    def fallbacks(self) -> list[ItemRecord]:
        """The items that did not come from the model."""
        return [r for r in self.items if r.source is Source.FALLBACK]

    def finish(self) -> None:
        """Set the status from the items."""
        if self.status is ReportStatus.FAILED or not self.items:
            self.status = self.status if self.items else ReportStatus.EMPTY
        elif self.fallbacks:
            self.status = ReportStatus.PARTIAL

    def to_json(self) -> dict[str, Any]:
        """JSON form, items sorted by name."""
        return {
            "kind": self.kind,
            "domain": self.domain,
            "status": self.status.value,
            "attempts": self.attempts,
            "from_llm": len(self.items) - len(self.fallbacks),
            "fallbacks": len(self.fallbacks),
            "items": [r.to_json() for r in sorted(self.items, key=lambda r: r.name)],
            "ignored": sorted(self.ignored),
        }


class GroupingAnswer(BaseModel):
    """The model's groups: predicate name -> group (values are checked per item)."""

    groups: dict[str, str | None]


class SkillItem(BaseModel):
    """The model's skill annotation of one operator."""

    skill: str | None
    object: str | None = None
    target: str | None = None


class SkillAnswer(BaseModel):
    """The model's skill annotations: operator name -> annotation (checked per item)."""

    operators: dict[str, SkillItem]


def _usage_text(domain: Domain, name: str) -> str:
    """Which actions need, make true and make false a predicate (what the model groups by)."""
    uses: dict[str, set[str]] = {"needed by": set(), "made true by": set(), "made false by": set()}
    for op in domain.operators.values():
        if any(lit.predicate == name for lit in op.precondition):
            uses["needed by"].add(op.name)
        for lit in op.effect:
            if lit.predicate == name:
                uses["made true by" if lit.positive else "made false by"].add(op.name)
    parts = [f"{how} {', '.join(sorted(ops))}" for how, ops in uses.items() if ops]
    return "; ".join(parts) if parts else "not used by any action"


def grouping_prompt(domain: Domain) -> str:
    """The grouping prompt for all predicates of a domain."""
    lines = [
        f"- {predicate_text(p, True)}: {_usage_text(domain, n)}"
        for n, p in sorted(domain.predicates.items())
    ]
    return load_prompt("fusion_grouping.txt").format(
        domain=domain.name, predicates="\n".join(lines)
    )


def skills_prompt(domain: Domain) -> str:
    """The skill annotation prompt for all operators of a domain."""
    ops = "\n\n".join(operator_text(op, True) for _, op in sorted(domain.operators.items()))
    return load_prompt("fusion_skills.txt").format(
        domain=domain.name, skills=", ".join(SKILLS), operators=ops
    )


def _keyed(answer: dict[str, Any], known: set[str], report: AnnotationReport) -> dict[str, Any]:
    """The answer's entries by declared name (PDDL names are case-insensitive); others ignored."""
    out: dict[str, Any] = {}
    for raw, value in answer.items():
        name = raw.strip().lower()
        if name in known and name not in out:
            out[name] = value
        else:
            why = "not declared in the domain" if name not in known else "given twice"
            report.ignored.append(f"{raw}: {why}")
    return out


def _ask(
    client: StructuredLLM,
    prompt: str,
    schema: type[BaseModel],
    stage: str,
    prompt_id: str,
    report: AnnotationReport,
) -> Any | None:
    """The validated answer, or None (report marked failed) when the model gave none usable."""
    try:
        result = client.complete_json(prompt, schema, stage=stage, prompt_id=prompt_id)
    except StructuredOutputError as exc:
        report.status = ReportStatus.FAILED
        report.attempts = len(exc.problems)
        report.ignored.append(f"no usable answer: {exc}")
        return None
    report.attempts = result.attempts
    return result.value


def check_group(value: str | None) -> tuple[str | None, str]:
    """A group answer as one of the four, or None and why not."""
    if value is None:
        return None, "no group given"
    group = value.strip().lower()
    if group not in GROUPS:
        return None, f"group {value!r} is not one of {', '.join(GROUPS)}"
    return group, ""


def check_skill(item: SkillItem, op: Operator) -> tuple[Skill | None, str]:
    """A skill answer as a Skill of this operator's parameters, or None and why not."""
    if item.skill is None:
        return None, ""
    verb = item.skill.strip().lower().replace(" ", "_").replace("-", "_")
    if verb not in SKILLS:
        return None, f"skill {item.skill!r} is not one of the 16 primitive skills"
    params = {p.name for p in op.parameters}
    chosen: list[str | None] = []
    for role, raw in (("object", item.object), ("target", item.target)):
        if raw is None or not raw.strip():
            chosen.append(None)
            continue
        name = raw.strip().lower()
        name = name if name.startswith("?") else "?" + name
        if name not in params:
            return None, f"{role} {raw!r} is not a parameter of {op.name}"
        chosen.append(name)
    obj, target = chosen
    if obj is not None and obj == target:
        return None, f"object and target are the same parameter {obj}"
    return Skill(verb, obj, target), ""


_NOT_ANSWERED = "the answer does not cover it"


@dataclass
class LLMGrouper:
    """Predicate groups from one LLM call per domain; the fallback grouper for bad items."""

    client: StructuredLLM
    fallback: Grouper = field(default_factory=HeuristicGrouper)
    stage: str = "grouping"
    reports: list[AnnotationReport] = field(default_factory=list)

    def groups(self, domain: Domain) -> dict[str, str]:
        """predicate name -> group."""
        report = AnnotationReport("groups", domain.name)
        self.reports.append(report)
        if not domain.predicates:
            report.finish()
            return {}
        fallback = self.fallback.groups(domain)
        answer = _ask(
            self.client,
            grouping_prompt(domain),
            GroupingAnswer,
            self.stage,
            "fusion_grouping",
            report,
        )
        given = _keyed(answer.groups, set(domain.predicates), report) if answer else {}
        out: dict[str, str] = {}
        for name in sorted(domain.predicates):
            if answer is None:
                group, why = None, "no usable answer"
            elif name not in given:
                group, why = None, _NOT_ANSWERED
            else:
                group, why = check_group(given[name])
            if group is not None:
                out[name] = group
                report.items.append(ItemRecord(name, Source.LLM, group))
            elif name in fallback:
                out[name] = fallback[name]
                report.items.append(ItemRecord(name, Source.FALLBACK, fallback[name], why))
        report.finish()
        return out


@dataclass
class LLMSkillAnnotator:
    """Skill annotations from one LLM call per domain; the fallback annotator for bad items."""

    client: StructuredLLM
    fallback: SkillAnnotator = field(default_factory=HeuristicAnnotator)
    stage: str = "grouping.skills"
    reports: list[AnnotationReport] = field(default_factory=list)

    def skills(self, domain: Domain) -> dict[str, Skill | None]:
        """operator name -> skill annotation."""
        report = AnnotationReport("skills", domain.name)
        self.reports.append(report)
        if not domain.operators:
            report.finish()
            return {}
        fallback = self.fallback.skills(domain)
        answer = _ask(
            self.client, skills_prompt(domain), SkillAnswer, self.stage, "fusion_skills", report
        )
        given = _keyed(answer.operators, set(domain.operators), report) if answer else {}
        out: dict[str, Skill | None] = {}
        for name, op in sorted(domain.operators.items()):
            if answer is None:
                skill, why = None, "no usable answer"
            elif name not in given:
                skill, why = None, _NOT_ANSWERED
            else:
                skill, why = check_skill(given[name], op)
            if not why:
                out[name] = skill
                report.items.append(ItemRecord(name, Source.LLM, _skill_json(skill)))
            else:
                out[name] = fallback.get(name)
                report.items.append(ItemRecord(name, Source.FALLBACK, _skill_json(out[name]), why))
        report.finish()
        return out


def _skill_json(skill: Skill | None) -> dict[str, Any] | None:
    return skill.to_json() if skill is not None else None


@dataclass
class KnownGroups:
    """The groups a metadata file already holds; the heuristic where it holds none."""

    meta: DomainMeta

    def groups(self, domain: Domain) -> dict[str, str]:
        """predicate name -> group."""
        heuristic = HeuristicGrouper().groups(domain)
        out: dict[str, str] = {}
        for name in sorted(domain.predicates):
            info = self.meta.predicates.get(name)
            group = info.group if info and info.group else heuristic.get(name)
            if group is not None:
                out[name] = group
        return out


@dataclass
class KnownSkills:
    """The skills a metadata file already holds; the heuristic where it holds none."""

    meta: DomainMeta

    def skills(self, domain: Domain) -> dict[str, Skill | None]:
        """operator name -> skill annotation."""
        heuristic = HeuristicAnnotator().skills(domain)
        out: dict[str, Skill | None] = {}
        for name in sorted(domain.operators):
            info = self.meta.operators.get(name)
            out[name] = info.skill if info and info.skill else heuristic.get(name)
        return out


def annotate_meta(
    domain: Domain, meta: DomainMeta, grouper: Grouper, annotator: SkillAnnotator
) -> DomainMeta:
    """`meta` with every group and skill replaced by the annotators' (sources kept)."""
    groups = grouper.groups(domain)
    skills = annotator.skills(domain)
    out = DomainMeta()
    for name in sorted(domain.predicates):
        info = meta.predicates.get(name, PredicateInfo())
        out.predicates[name] = PredicateInfo(groups.get(name, info.group), list(info.sources))
    for name in sorted(domain.operators):
        oinfo = meta.operators.get(name, OperatorInfo())
        out.operators[name] = OperatorInfo(skills.get(name, oinfo.skill), list(oinfo.sources))
    return out


def llm_annotate(
    domain: Domain, meta: DomainMeta, client: StructuredLLM
) -> tuple[DomainMeta, list[AnnotationReport]]:
    """Re-annotate a domain's metadata by LLM; items the model gets wrong keep `meta`'s value."""
    grouper = LLMGrouper(client, KnownGroups(meta))
    annotator = LLMSkillAnnotator(client, KnownSkills(meta))
    new = annotate_meta(domain, meta, grouper, annotator)
    return new, grouper.reports + annotator.reports
