"""`domain.meta.json`: provenance, predicate groups and skill annotations (DESIGN.md §3)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from unidomain.errors import InputError
from unidomain.files import atomic_write_json, read_json

META_FILENAME = "domain.meta.json"
GROUPS = ("category", "state", "spatial", "affordance")
# The 16 primitive robot skills every method is given (DESIGN §5), as annotation verbs.
SKILLS = (
    "pick_up",
    "put_down",
    "open",
    "close",
    "fold",
    "wipe",
    "scrunch",
    "stir",
    "push",
    "slide",
    "press",
    "turn_on",
    "turn_off",
    "pull",
    "pour",
    "lean",
)


@dataclass(frozen=True)
class Skill:
    """The primitive skill an operator means, and which of its parameters are object and target."""

    verb: str
    object: str | None = None
    target: str | None = None

    def to_json(self) -> dict[str, Any]:
        """`{"verb", "object", "target"}`."""
        return {"verb": self.verb, "object": self.object, "target": self.target}

    def renamed(self, mapping: dict[str, str]) -> Skill:
        """The annotation with parameters renamed by `mapping` (others unchanged)."""
        obj = mapping.get(self.object, self.object) if self.object else None
        tgt = mapping.get(self.target, self.target) if self.target else None
        return Skill(self.verb, obj, tgt)


@dataclass
class PredicateInfo:
    """Metadata of one predicate: its group and the original nodes merged into it."""

    group: str | None = None
    sources: list[str] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        """`{"group", "sources"}` with sorted sources."""
        return {"group": self.group, "sources": sorted(set(self.sources))}


@dataclass
class OperatorInfo:
    """Metadata of one operator: its skill annotation and the original nodes merged into it."""

    skill: Skill | None = None
    sources: list[str] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        """`{"skill", "sources"}` with sorted sources."""
        return {
            "skill": self.skill.to_json() if self.skill else None,
            "sources": sorted(set(self.sources)),
        }


@dataclass
class DomainMeta:
    """Everything `domain.meta.json` holds about a domain."""

    predicates: dict[str, PredicateInfo] = field(default_factory=dict)
    operators: dict[str, OperatorInfo] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The exact DESIGN.md §3 shape: `{"predicates": {...}, "operators": {...}}`."""
        return {
            "predicates": {n: self.predicates[n].to_json() for n in sorted(self.predicates)},
            "operators": {n: self.operators[n].to_json() for n in sorted(self.operators)},
        }


def source_ref(domain_id: str, name: str) -> str:
    """A provenance entry: `<atomic domain id>/<name in that domain>`."""
    return f"{domain_id}/{name}"


def _fail(path: str, where: str, problem: str) -> InputError:
    return InputError(f"{path}: {where}: {problem}")


def _sources(value: Any, path: str, where: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(s, str) and "/" in s for s in value):
        raise _fail(path, where, "sources must be a list of '<domain id>/<name>' strings")
    return list(value)


def _skill(value: Any, path: str, where: str) -> Skill | None:
    if value is None:
        return None
    if not isinstance(value, dict) or not isinstance(value.get("verb"), str):
        raise _fail(path, where, 'skill must be null or {"verb", "object", "target"}')
    verb = value["verb"]
    if verb not in SKILLS:
        raise _fail(path, where, f"unknown skill verb '{verb}' (known: {', '.join(SKILLS)})")
    obj, tgt = value.get("object"), value.get("target")
    for role, param in (("object", obj), ("target", tgt)):
        if param is not None and (not isinstance(param, str) or not param.startswith("?")):
            raise _fail(path, where, f"skill {role} must be null or a ?parameter, got {param!r}")
    return Skill(verb, obj, tgt)


def meta_from_json(data: Any, path: str = "<meta>") -> DomainMeta:
    """Validate and build a DomainMeta from parsed JSON; errors name the file and the entry."""
    if not isinstance(data, dict):
        raise _fail(path, "top level", "expected an object with 'predicates' and 'operators'")
    unknown = sorted(set(data) - {"predicates", "operators"})
    if unknown:
        raise _fail(path, "top level", f"unknown key(s) {', '.join(unknown)}")
    meta = DomainMeta()
    preds = data.get("predicates", {})
    ops = data.get("operators", {})
    if not isinstance(preds, dict) or not isinstance(ops, dict):
        raise _fail(path, "top level", "'predicates' and 'operators' must be objects")
    for name, entry in preds.items():
        where = f"predicates.{name}"
        if not isinstance(entry, dict):
            raise _fail(path, where, "expected an object")
        group = entry.get("group")
        if group is not None and group not in GROUPS:
            raise _fail(path, where, f"unknown group '{group}' (known: {', '.join(GROUPS)})")
        meta.predicates[name] = PredicateInfo(
            group, _sources(entry.get("sources", []), path, where)
        )
    for name, entry in ops.items():
        where = f"operators.{name}"
        if not isinstance(entry, dict):
            raise _fail(path, where, "expected an object")
        meta.operators[name] = OperatorInfo(
            _skill(entry.get("skill"), path, where), _sources(entry.get("sources", []), path, where)
        )
    return meta


def read_meta(path: str | Path) -> DomainMeta:
    """Read and validate a `domain.meta.json`."""
    p = Path(path)
    if not p.exists():
        raise InputError(f"{p}: metadata file not found")
    return meta_from_json(read_json(p), str(p))


def write_meta(path: str | Path, meta: DomainMeta) -> None:
    """Write `domain.meta.json` atomically, keys sorted."""
    atomic_write_json(path, meta.to_json())
