"""The offline structural judge: arity, types, roles in operators, negation, antonyms, names.

Embedding similarity only proposes candidates (antonyms often score higher than synonyms);
this judge decides from arity and types, the predicates' roles in operators, negation words
and antonyms, and normalized names. Its word tables are data files in `unidomain/domains/words/`.
"""

from __future__ import annotations

from unidomain.domains.normalize import Relation, relation
from unidomain.domains.skills import verb_class
from unidomain.domains.words import SPATIAL_CONCEPTS
from unidomain.fusion.judges.question import (
    Decision,
    OperatorQuestion,
    PredicateQuestion,
    Verdict,
    pick_name,
)
from unidomain.fusion.judges.structural.identifiers import identifiers_differ
from unidomain.fusion.roles import (
    ADD,
    DEL,
    PRE,
    PRE_NOT,
    PredicateRoles,
    position_similarity,
    role_agreement,
    role_conflicts,
)


def _effect_conflict(q: PredicateQuestion) -> bool:
    """Whether the two predicates' only role conflict is one verb adding one and deleting
    the other (see `role_conflicts`)."""
    found = role_conflicts(q.left_roles, q.right_roles)
    return len(found) == 1 and found[0][1] in (ADD, DEL)


def _static(roles: PredicateRoles) -> bool:
    """Whether no operator changes the predicate (only required, or unused)."""
    return all(role in (PRE, PRE_NOT) for _, role in roles.profile)


def order_guessed(q: PredicateQuestion) -> str | None:
    """Why the argument line-up of two static relations is a guess, or None: several orders
    fit the types, and their operators' company cannot tell (moving up and moving down use
    one `above` either way round, so roles read off mirrored actions point both ways)."""
    if len(q.orders) < 2 or not (_static(q.left_roles) and _static(q.right_roles)):
        return None
    return f"argument order a guess ({len(q.orders)} orders fit the types of static relations)"


MIN_SHARED_ROLES = 3
MIN_POSITION_SIMILARITY = 0.3


class StructuralJudge:
    """Offline, deterministic judge from arity, types, roles, negation, antonyms and names."""

    name = "structural"

    def judge_predicates(self, q: PredicateQuestion) -> Decision:
        """Merge two predicates or keep them apart."""
        rel = relation(q.left_key, q.right_key)
        agree, conflicts = role_agreement(q.left_roles, q.right_roles)
        refusal = self.refusal(q)
        if refusal is not None:
            return Decision(Verdict.SEPARATE, True, self.name, refusal)
        identity = tuple(range(q.left.arity))
        # A converse name means swapped arguments; keep it only if the roles say so.
        orders = (
            tuple(o for o in q.orders if o != identity) if rel is Relation.CONVERSE else q.orders
        )
        order = max(
            orders,
            key=lambda o: (
                round(position_similarity(q.left_roles, q.right_roles, o), 6),
                -orders.index(o),
            ),
        )
        verdict, certain, why = self._verdict(q, rel, order, agree, conflicts)
        if verdict is Verdict.SEPARATE:
            return Decision(verdict, certain, self.name, why)
        name = pick_name(q.left.name, q.right.name, q.left_weight, q.right_weight)
        note = f" (arguments reordered {list(order)})" if order != identity else ""
        return Decision(verdict, certain, self.name, why + note, name, order)

    @staticmethod
    def refusal(q: PredicateQuestion) -> str | None:
        """Why two predicates certainly differ, or None when the evidence must be weighed."""
        left, right = q.left, q.right
        rel = relation(q.left_key, q.right_key)
        agree, conflicts = role_agreement(q.left_roles, q.right_roles)
        if left.arity != right.arity:
            return f"arity {left.arity} vs {right.arity}"
        if not q.orders:
            return f"argument types {left.types} and {right.types} are incompatible"
        if (apart := identifiers_differ(left.name, right.name, nullary=not left.arity)) is not None:
            return f"names of different objects: {apart}"
        if rel is Relation.NEGATED:
            return f"one name negates the other ({q.left_key} vs {q.right_key})"
        if rel is Relation.ANTONYM:
            return f"antonyms ({q.left_key} vs {q.right_key})"
        if q.right_key in q.left_opposites or q.left_key in q.right_opposites:
            return "an operator adds one and deletes the other: opposites"
        # Roles come from the verbs of operator names, and one verb often covers mirrored
        # actions (moving a car to the curb adds `at_curb`, moving it off deletes it): one
        # effect conflict against names that say the same is no refusal
        alike = rel is Relation.EQUAL and _effect_conflict(q)
        if conflicts and not agree and not alike:
            return f"opposite roles under the same skills ({conflicts} conflicts)"
        identity = tuple(range(left.arity))
        if rel is Relation.CONVERSE and all(o == identity for o in q.orders):
            return (
                f"converse names ({q.left_key} vs {q.right_key}) but no other "
                "argument order fits the types"
            )
        return None

    def _verdict(
        self,
        q: PredicateQuestion,
        rel: Relation,
        order: tuple[int, ...],
        agree: int,
        conflicts: int,
    ) -> tuple[Verdict, bool, str]:
        """(verdict, certain, reason) for two predicates no certain refusal separates."""
        keys = f"({q.left_key} vs {q.right_key})"
        if rel is Relation.EQUAL:
            certain = conflicts == 0
            why = "same normalized name" + ("" if certain else f" but {conflicts} role conflicts")
            return Verdict.MERGE, certain, why
        if rel is Relation.CONVERSE:
            identity = tuple(range(q.left.arity))
            if position_similarity(q.left_roles, q.right_roles, order) > position_similarity(
                q.left_roles, q.right_roles, identity
            ):
                why = f"converse names {keys} with swapped arguments, as their roles show"
                return Verdict.MERGE, False, why
            why = f"converse names {keys} and the roles do not show swapped arguments"
            return Verdict.SEPARATE, False, why
        if rel in (Relation.SUBSET, Relation.COMPLEMENT) and conflicts == 0:
            how = (
                "one name refines the other"
                if rel is Relation.SUBSET
                else "one name negates the other's antonym"
            )
            return Verdict.MERGE, False, f"{how} {keys}, roles agree ({agree})"
        if self._same_roles(q, order, conflicts):
            why = f"unrelated names {keys} but the same roles under the same skills ({agree})"
            return Verdict.MERGE, False, why
        return Verdict.SEPARATE, False, f"different concepts {keys}"

    @staticmethod
    def _same_roles(q: PredicateQuestion, order: tuple[int, ...], conflicts: int) -> bool:
        """Structural evidence that two differently named predicates are one concept.

        One's (skill, role) profile must lie inside the other's, with at least
        MIN_SHARED_ROLES roles and no conflict, and their arguments must keep similar
        company (position similarity at least MIN_POSITION_SIMILARITY). Names like `clear`
        and `free_top` share no word; their roles give them away.
        """
        a, b = q.left_roles.profile, q.right_roles.profile
        small, large = (a, b) if len(a) <= len(b) else (b, a)
        if conflicts or len(small) < MIN_SHARED_ROLES or not small <= large:
            return False
        # Relations the names state outright (in a pot vs on a pot) are not overruled by roles:
        # putting a lid on and putting food in play the same roles.
        lrel = q.left_key.concepts & SPATIAL_CONCEPTS
        rrel = q.right_key.concepts & SPATIAL_CONCEPTS
        if lrel and rrel and lrel != rrel:
            return False
        similarity = position_similarity(q.left_roles, q.right_roles, order)
        return similarity >= MIN_POSITION_SIMILARITY

    @staticmethod
    def operator_refusal(q: OperatorQuestion) -> str | None:
        """Why two operators certainly are not one action, or None: aligned parameters of
        different types, contradictions in their union, or no effect in common."""
        narrowed = narrowed_types(q)
        if narrowed is not None:
            return narrowed
        if q.contradictions:
            return f"their union contradicts itself ({'; '.join(q.contradictions)})"
        if not q.left.effect & q.right_aligned.effect:
            return "no effect in common"
        return None

    def judge_operators(self, q: OperatorQuestion) -> Decision:
        """Merge two operators or keep them apart (the caller rejects contradictory unions)."""
        left, right = q.left, q.right_aligned
        vl, vr = verb_class(left.name), verb_class(q.right.name)
        eff_l, eff_r = left.effect, right.effect
        aligned_all = len(q.alignment.pairs) == len(q.right.parameters) == len(left.parameters)
        narrowed = narrowed_types(q)
        if narrowed is not None:
            return Decision(Verdict.SEPARATE, False, self.name, narrowed)
        name = pick_name(left.name, q.right.name, q.left_weight, q.right_weight)
        if eff_l == eff_r and aligned_all:
            if vl == vr:
                return Decision(
                    Verdict.MERGE, True, self.name, f"same skill ({vl}) and identical effects", name
                )
            return Decision(
                Verdict.MERGE, False, self.name, f"identical effects, skills {vl} vs {vr}", name
            )
        shared = eff_l & eff_r
        if vl == vr and shared and (eff_l <= eff_r or eff_r <= eff_l):
            return Decision(
                Verdict.MERGE,
                False,
                self.name,
                f"same skill ({vl}), one's effects contain the other's",
                name,
            )
        if not shared:
            return Decision(Verdict.SEPARATE, True, self.name, "no effect in common")
        return Decision(
            Verdict.SEPARATE,
            False,
            self.name,
            f"effects differ ({len(shared)} shared of {len(eff_l | eff_r)})",
        )


def narrowed_types(q: OperatorQuestion) -> str | None:
    """Why aligning the two operators would narrow a parameter's type, or None."""
    ltypes = {p.name: p.type for p in q.left.parameters}
    rtypes = {p.name: p.type for p in q.right.parameters}
    narrowed = [
        f"{r}-{rtypes[r]}/{lname}-{ltypes[lname]}"
        for r, lname in q.alignment.pairs
        if rtypes[r] != ltypes[lname]
    ]
    if not narrowed:
        return None
    shown = ", ".join(narrowed)
    return f"aligned parameters have different types (a union would narrow them): {shown}"


Signals = tuple[tuple[str, ...], tuple[str, ...]]


def predicate_signals(q: PredicateQuestion) -> Signals:
    """(for, against): the structural evidence on a predicate pair, each signal in words.

    For: related names (equal, subset, complement, converse, overlap) and shared roles.
    Against: names with nothing in common, role conflicts, and converse names whose roles
    do not show the swapped arguments the names promise.
    """
    rel = relation(q.left_key, q.right_key)
    agree, conflicts = role_agreement(q.left_roles, q.right_roles)
    pro: list[str] = []
    con: list[str] = []
    if rel is Relation.DISJOINT:
        con.append("names share no concept")
    elif rel not in (Relation.NEGATED, Relation.ANTONYM):
        pro.append(f"related names ({rel.value})")
    else:
        con.append(f"names are {rel.value}")
    if agree:
        pro.append(f"{agree} shared roles")
    if conflicts:
        con.append(f"{conflicts} role conflicts")
    guess = order_guessed(q)
    if guess is not None:
        con.append(guess)
    if rel is Relation.CONVERSE and q.orders:
        identity = tuple(range(q.left.arity))
        swapped = max(
            (position_similarity(q.left_roles, q.right_roles, o) for o in q.orders),
            default=0.0,
        )
        if swapped <= position_similarity(q.left_roles, q.right_roles, identity):
            con.append("roles do not show swapped arguments")
    return tuple(pro), tuple(con)


def operator_signals(q: OperatorQuestion) -> Signals:
    """(for, against): the structural evidence on an operator pair, each signal in words.

    For: the same skill class, effects in common. Against: different skill classes,
    effects that differ, aligned parameters of different types, contradictions in the union.
    """
    left, right = q.left, q.right_aligned
    vl, vr = verb_class(left.name), verb_class(q.right.name)
    shared = left.effect & right.effect
    pro: list[str] = []
    con: list[str] = []
    if vl == vr:
        pro.append(f"same skill ({vl})")
    else:
        con.append(f"skills {vl} vs {vr}")
    if shared:
        pro.append(f"{len(shared)} shared effects")
    if left.effect != right.effect:
        con.append(f"{len(left.effect ^ right.effect)} effects not shared")
    rtypes = {p.name: p.type for p in q.right.parameters}
    ltypes = {p.name: p.type for p in left.parameters}
    if any(rtypes[r] != ltypes[lname] for r, lname in q.alignment.pairs):
        con.append("aligned parameters of different types")
    if q.contradictions:
        con.append(f"{len(q.contradictions)} contradictions in the union")
    return tuple(pro), tuple(con)
