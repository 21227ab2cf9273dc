"""Types of two domains fused into one: the merged hierarchy, subtype queries, constants."""

from __future__ import annotations

from unidomain.pddl.model import OBJECT, Domain


class TypeSystem:
    """Subtype queries over a merged type hierarchy."""

    def __init__(self, types: dict[str, str]) -> None:
        self._probe = Domain("types", types=types)

    def compatible(self, a: str, b: str) -> bool:
        """Whether one type is the other or descends from it."""
        return self._probe.is_subtype(a, b) or self._probe.is_subtype(b, a)

    def general(self, a: str, b: str) -> str:
        """The more general of two compatible types (object when unrelated)."""
        if self._probe.is_subtype(a, b):
            return b
        if self._probe.is_subtype(b, a):
            return a
        return OBJECT

    def specific(self, a: str, b: str) -> str | None:
        """The more specific of two compatible types, None when unrelated."""
        if self._probe.is_subtype(a, b):
            return a
        if self._probe.is_subtype(b, a):
            return b
        return None


def merge_types(left: dict[str, str], right: dict[str, str]) -> tuple[dict[str, str], list[str]]:
    """The union of two type hierarchies; a type with two parents keeps the more specific one."""
    out = dict(left)
    notes: list[str] = []
    for tp in sorted(right):
        parent = right[tp]
        if tp not in out or out[tp] == parent:
            out[tp] = parent
            continue
        if out[tp] == OBJECT:
            out[tp] = parent
        elif parent != OBJECT:
            notes.append(
                f"type '{tp}' has parent '{out[tp]}' on the left and '{parent}' on the "
                f"right; kept '{out[tp]}'"
            )
    for tp in sorted(out):
        seen, cur = {tp}, out[tp]
        while cur in out:
            if cur in seen:
                notes.append(f"type '{tp}' would be its own ancestor; its parent is now object")
                out[tp] = OBJECT
                break
            seen.add(cur)
            cur = out[cur]
    return out, notes


def merge_constants(ld: Domain, rd: Domain, ts: TypeSystem, notes: list[str]) -> dict[str, str]:
    """Both sides' constants; a constant typed differently keeps the more specific type."""
    constants = dict(ld.constants)
    for cname, ctype in sorted(rd.constants.items()):
        if cname in constants and constants[cname] != ctype:
            spec = ts.specific(constants[cname], ctype)
            if spec is None:
                notes.append(
                    f"constant '{cname}' is a '{constants[cname]}' on the left "
                    f"and a '{ctype}' on the right; kept '{constants[cname]}'"
                )
            else:
                constants[cname] = spec
        else:
            constants[cname] = ctype
    return constants
