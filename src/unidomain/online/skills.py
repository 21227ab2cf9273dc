"""Plan steps to skill commands: structured `{verb, object, target}` and in words."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from unidomain.domains import DomainMeta, Skill
from unidomain.pddl.model import Domain, PlanStep

# Targets that things go into rather than onto.
_CONTAINERS = ("bowl", "pot", "drawer", "box", "cup", "basket", "bin", "jar", "pan", "sink")

# How each of the 16 skills reads; {o} is the object, {t} the target, {prep} in/on.
_PHRASES: dict[str, tuple[str, str]] = {
    # verb: (without target, with target)
    "pick_up": ("pick up the {o}", "pick up the {o} from the {t}"),
    "put_down": ("put down the {o}", "put the {o} {prep} the {t}"),
    "open": ("open the {o}", "open the {o}"),
    "close": ("close the {o}", "close the {o}"),
    "fold": ("fold the {o}", "fold the {o}"),
    "wipe": ("wipe the {o}", "wipe the {t} with the {o}"),
    "scrunch": ("scrunch the {o}", "scrunch the {o}"),
    "stir": ("stir the {o}", "stir the {t} with the {o}"),
    "push": ("push the {o}", "push the {o} to the {t}"),
    "slide": ("slide the {o}", "slide the {o} to the {t}"),
    "press": ("press the {o}", "press the {o}"),
    "turn_on": ("turn on the {o}", "turn on the {o}"),
    "turn_off": ("turn off the {o}", "turn off the {o}"),
    "pull": ("pull the {o}", "pull the {o} from the {t}"),
    "pour": ("pour the {o}", "pour the {o} into the {t}"),
    "lean": ("lean the {o}", "lean the {o} against the {t}"),
}


@dataclass(frozen=True)
class SkillCommand:
    """One plan step as a command for a language-conditioned policy."""

    step: int
    action: str  # the plan step, "(op a b)"
    verb: str | None
    object: str | None
    target: str | None
    words: str

    def to_json(self) -> dict[str, Any]:
        """`{"step", "action", "verb", "object", "target", "words"}`."""
        return {
            "step": self.step,
            "action": self.action,
            "verb": self.verb,
            "object": self.object,
            "target": self.target,
            "words": self.words,
        }


def spoken(name: str) -> str:
    """An object name as words: `yellow_drawer` -> `yellow drawer`."""
    return " ".join(part for part in name.replace("-", "_").split("_") if part)


def _preposition(target: str, target_type: str | None) -> str:
    words = f"{target} {target_type or ''}".lower()
    return "in" if any(c in words for c in _CONTAINERS) else "on"


def phrase(verb: str, obj: str | None, target: str | None, target_type: str | None = None) -> str:
    """The words of a skill call, e.g. `put the corn in the orange bowl`."""
    bare, with_target = _PHRASES[verb]
    o = spoken(obj) if obj else "object"
    if target is None:
        return bare.format(o=o)
    return with_target.format(o=o, t=spoken(target), prep=_preposition(target, target_type))


def _bind(skill: Skill, params: tuple[str, ...], args: tuple[str, ...]) -> tuple[str | None, ...]:
    binding = dict(zip(params, args))
    return (
        binding.get(skill.object) if skill.object else None,
        binding.get(skill.target) if skill.target else None,
    )


def skill_command(
    domain: Domain,
    meta: DomainMeta | None,
    step: PlanStep,
    index: int,
    object_types: dict[str, str] | None = None,
) -> SkillCommand:
    """The skill command of one plan step (an operator without annotation keeps its name)."""
    op = domain.operators.get(step.operator)
    info = meta.operators.get(step.operator) if meta else None
    skill = info.skill if info else None
    if op is None or skill is None or skill.verb not in _PHRASES:
        words = " ".join([spoken(step.operator), *(spoken(a) for a in step.args)])
        return SkillCommand(index, str(step), None, None, None, words)
    if any(p is not None and p not in op.parameter_names for p in (skill.object, skill.target)):
        # The annotation names a parameter the operator lacks: no reliable skill call.
        words = " ".join([spoken(step.operator), *(spoken(a) for a in step.args)])
        return SkillCommand(index, str(step), None, None, None, words)
    obj, target = _bind(skill, op.parameter_names, step.args)
    target_type = (object_types or {}).get(target) if target else None
    return SkillCommand(
        index, str(step), skill.verb, obj, target, phrase(skill.verb, obj, target, target_type)
    )


def plan_skills(
    domain: Domain,
    meta: DomainMeta | None,
    steps: tuple[PlanStep, ...],
    object_types: dict[str, str] | None = None,
) -> list[SkillCommand]:
    """Skill commands of every plan step, numbered from 1."""
    return [
        skill_command(domain, meta, step, i, object_types) for i, step in enumerate(steps, start=1)
    ]


def annotation_problems(domain: Domain, meta: DomainMeta | None, folder: str = "") -> list[str]:
    """Why plan steps of `domain` would have no skill call: one warning per problem.

    A missing `domain.meta.json`, an operator without a skill annotation, or an annotation
    naming a parameter the operator lacks.
    """
    where = f"{folder}: " if folder else ""
    if meta is None:
        return [f"{where}no domain.meta.json: plan steps have no skill annotation"]
    problems = []
    for name in sorted(domain.operators):
        info = meta.operators.get(name)
        skill = info.skill if info else None
        if skill is None:
            problems.append(f"{where}operator {name} has no skill annotation")
            continue
        params = domain.operators[name].parameter_names
        for role, param in (("object", skill.object), ("target", skill.target)):
            if param is not None and param not in params:
                problems.append(
                    f"{where}operator {name}: the skill annotation's {role} {param} is not one "
                    f"of its parameters ({' '.join(params) or 'none'})"
                )
    return problems
