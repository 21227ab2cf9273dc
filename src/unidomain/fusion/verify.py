"""Checks after every fusion node: PDDL checks, no dangling predicate, unique operators,
provenance conserved, and the input atomic domains' test problems still solve."""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from unidomain.domains.fused import FusedDomain, Rename, rename_problem
from unidomain.domains.meta import OperatorInfo, PredicateInfo
from unidomain.pddl.checks import check_domain
from unidomain.pddl.model import EQUALITY, OBJECT, Domain, Literal, Operator, Plan, Problem
from unidomain.pddl.simulate import validate_plan
from unidomain.planner import DEFAULT_SATISFICING, Limits, PlanResult, solve_many

SourcedInfo = PredicateInfo | OperatorInfo


@dataclass(frozen=True)
class LeafTests:
    """An atomic domain's test problems (file name, problem), and the domain they were
    written for (its own types and predicates: what those tests can speak about)."""

    domain: Domain
    problems: list[tuple[str, Problem]]


TestSet = Mapping[str, LeafTests]  # leaf id -> its tests


@dataclass
class NodeCheck:
    """The outcome of the checks of one node."""

    problems: list[str] = field(default_factory=list)
    tests: list[dict[str, Any]] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Whether every check passed."""
        return not self.problems

    @property
    def failed_stage(self) -> str | None:
        """Which check failed: "structure" (no planner involved) or "smoke"; None if none."""
        if self.ok:
            return None
        return "smoke" if self.tests else "structure"  # the smoke test runs on sound domains

    def to_json(self) -> dict[str, Any]:
        """JSON form."""
        return {"ok": self.ok, "problems": self.problems, "tests": self.tests}


def _dangling_predicates(fused: FusedDomain) -> list[str]:
    """Predicates used but not declared, or declared and no longer used though once they were."""
    dom = fused.domain
    used = dom.used_predicates()
    out = [
        f"dangling predicate: '{name}' is used but not declared"
        for name in sorted(used - set(dom.predicates))
    ]
    for name in sorted(set(dom.predicates) - used):
        info = fused.meta.predicates.get(name)
        if info and set(info.sources) & fused.used_sources:
            out.append(
                f"dangling predicate: '{name}' is no longer used by any operator, "
                "though its sources were"
            )
    return out


def _provenance_problems(
    kind: str, table: Mapping[str, SourcedInfo], child_tables: Sequence[Mapping[str, SourcedInfo]]
) -> list[str]:
    """Sources of the children that the fused domain lost, or holds more than once."""
    out: list[str] = []
    have: Counter[str] = Counter(s for i in table.values() for s in set(i.sources))
    want: Counter[str] = Counter(
        s for t in child_tables for i in t.values() for s in set(i.sources)
    )
    for src in sorted(set(want) - set(have)):
        out.append(f"lost {kind}: source '{src}' is in no {kind} of the fused domain")
    for src, n in sorted(have.items()):
        if n > 1:
            out.append(f"duplicated {kind}: source '{src}' is in {n} {kind}s")
    return out


def _rename_problems(fused: FusedDomain) -> list[str]:
    """Renames that point at no predicate of the right arity."""
    out: list[str] = []
    for leaf, renames in sorted(fused.renames.items()):
        for orig, r in sorted(renames.items()):
            pred = fused.domain.predicates.get(r.name)
            if pred is None or pred.arity != len(r.order):
                out.append(
                    f"rename of {leaf}/{orig} points at '{r.name}', which is not a "
                    f"predicate of that arity"
                )
    return out


def structural_problems(fused: FusedDomain, children: list[FusedDomain]) -> list[str]:
    """Everything wrong with a fused domain that needs no planner."""
    out: list[str] = []
    dom = fused.domain
    out += [f"check: {d.message} [{d.code}]" for d in check_domain(dom) if d.is_error]
    out += _dangling_predicates(fused)
    meta = fused.meta
    out += _provenance_problems("predicate", meta.predicates, [c.meta.predicates for c in children])
    out += _provenance_problems("operator", meta.operators, [c.meta.operators for c in children])
    n_children = sum(len(c.domain.operators) for c in children)
    if len(dom.operators) > n_children:
        out.append(f"{len(dom.operators)} operators from {n_children}: operators were invented")
    if set(dom.operators) != set(fused.meta.operators) or set(dom.predicates) != set(
        fused.meta.predicates
    ):
        out.append("metadata and domain name different predicates or operators")
    out += _rename_problems(fused)
    return out


PlanKey = tuple[str, str]  # (leaf id, test file name)
SMOKE_PLANNER = DEFAULT_SATISFICING
SMOKE_LIMITS = Limits(time_s=30.0, memory_mb=2048)


def solve_all(
    tasks: list[tuple[Domain, Problem]], config: str = SMOKE_PLANNER, limits: Limits | None = None
) -> list[PlanResult]:
    """Solve every (domain, problem) in parallel (at most 4 planners); results in input order."""
    return solve_many(tasks, config, limits or SMOKE_LIMITS, workers=min(4, os.cpu_count() or 1))


def _operator_map(child: FusedDomain, fused: FusedDomain) -> dict[str, str]:
    """Each operator of `child` -> the operator of `fused` that holds all of its sources."""
    out: dict[str, str] = {}
    for name, info in child.meta.operators.items():
        srcs = set(info.sources)
        for fname, finfo in fused.meta.operators.items():
            if srcs and srcs <= set(finfo.sources):
                out[name] = fname
                break
    return out


def _carried_plan(
    plan: Plan | None, leaf: str, fused: FusedDomain, children: Sequence[FusedDomain]
) -> Plan | None:
    """A child's plan in the fused domain's operator names (merges may rename operators)."""
    if plan is None:
        return None
    child = next((c for c in children if leaf in c.leaves), None)
    if child is None:
        return plan
    names = _operator_map(child, fused)
    steps = tuple(replace(st, operator=names.get(st.operator, st.operator)) for st in plan.steps)
    return replace(plan, steps=steps)


def _reusable(domain: Domain, problem: Problem, plan: Plan | None) -> bool:
    return plan is not None and validate_plan(domain, problem, plan).valid


def _statable(lit: Literal, op: Operator, leaf: Domain, forms: list[tuple[str, Rename]]) -> bool:
    """Whether the leaf could have said this precondition: one of its predicates becomes it,
    with every argument's type one the leaf gives that argument."""
    types = {p.name: p.type for p in op.parameters}
    for orig, ren in forms:
        params = leaf.predicates[orig].params
        if all(
            a not in types
            or (
                (types[a] in leaf.types or types[a] == OBJECT)
                and leaf.is_subtype(types[a], params[ren.order[k]].type)
            )
            for k, a in enumerate(lit.args)
        ):
            return True
    return False


def leaf_view(fused: FusedDomain, leaf: str, leaf_domain: Domain) -> Domain:
    """The fused domain as one leaf's tests can judge it: preconditions the leaf could not
    have stated (a predicate it never had, or an object type it gives no such predicate) are
    left out.

    A demonstration that never saw a lid cannot say whether its pot was covered, and one whose
    bowls are not items cannot say that a bowl stands on the table; a merge that adds such a
    precondition from another demonstration is new knowledge, not a broken test. Merges that
    break what the leaf did say still fail its tests.
    """
    forms: dict[str, list[tuple[str, Rename]]] = {}
    for orig, ren in sorted(fused.renames[leaf].items()):
        if orig in leaf_domain.predicates:
            forms.setdefault(ren.name, []).append((orig, ren))
    ops = {}
    for n, op in fused.domain.operators.items():
        pre = frozenset(
            x
            for x in op.precondition
            if x.predicate == EQUALITY
            or (x.predicate in forms and _statable(x, op, leaf_domain, forms[x.predicate]))
        )
        ops[n] = replace(op, precondition=pre)
    return replace(fused.domain, operators=ops)


def smoke_tests(
    fused: FusedDomain,
    tests: TestSet,
    config: str = SMOKE_PLANNER,
    limits: Limits | None = None,
    known: Mapping[PlanKey, Plan] | None = None,
    plans: dict[PlanKey, Plan] | None = None,
    children: Sequence[FusedDomain] = (),
) -> tuple[list[str], list[dict[str, Any]]]:
    """Solve every stored test problem of the atomic domains below `fused`, renamed, each on
    its leaf's view of the fused domain (`leaf_view`).

    A test whose plan from a child node (`known`) still validates in the fused domain is
    solved without a planner call: merges that left its operators alone cannot break it, and
    the validation says exactly when they did. Every plan found or kept goes into `plans`.
    """
    limits = limits or SMOKE_LIMITS
    known = known or {}
    jobs = [
        (
            leaf,
            name,
            replace(rename_problem(problem, fused.renames[leaf]), domain_name=fused.domain.name),
        )
        for leaf in fused.leaves
        if leaf in tests
        for name, problem in tests[leaf].problems
    ]
    views = {
        leaf: leaf_view(fused, leaf, tests[leaf].domain)
        for leaf in fused.leaves
        if leaf in tests and tests[leaf].problems
    }
    kept: dict[PlanKey, Plan] = {}
    for leaf, name, problem in jobs:
        carried = _carried_plan(known.get((leaf, name)), leaf, fused, children)
        if carried is not None and _reusable(views[leaf], problem, carried):
            kept[(leaf, name)] = carried
    todo = [job for job in jobs if (job[0], job[1]) not in kept]
    outcomes = solve_all([(views[leaf], problem) for leaf, _, problem in todo], config, limits)
    solved = dict(zip([(leaf, name) for leaf, name, _ in todo], outcomes))
    problems: list[str] = []
    results: list[dict[str, Any]] = []
    for leaf, test_name, _ in jobs:
        key = (leaf, test_name)
        if key in kept:
            results.append(
                {
                    "leaf": leaf,
                    "test": test_name,
                    "status": "solved_satisficing",
                    "plan_length": len(kept[key].steps),
                    "reused": True,
                }
            )
            if plans is not None:
                plans[key] = kept[key]
            continue
        res = solved[key]
        results.append(
            {
                "leaf": leaf,
                "test": test_name,
                "status": res.status.value,
                "plan_length": len(res.plan) if res.plan else None,
                "reused": False,
            }
        )
        if res.status.solved and res.plan is not None and plans is not None:
            plans[key] = res.plan
        if not res.status.solved:
            problems.append(
                f"test {leaf}/tests/{test_name} no longer solves: "
                f"{res.status.value} {res.reason}".rstrip()
            )
    return problems, results


def check_node(
    fused: FusedDomain,
    children: list[FusedDomain],
    tests: TestSet | None,
    planner_config: str = SMOKE_PLANNER,
    known: Mapping[PlanKey, Plan] | None = None,
    plans: dict[PlanKey, Plan] | None = None,
) -> NodeCheck:
    """Every check of one node; `tests` None skips the planner smoke test."""
    check = NodeCheck(structural_problems(fused, children))
    if tests is not None and check.ok:
        problems, results = smoke_tests(
            fused, tests, planner_config, known=known, plans=plans, children=children
        )
        check.problems += problems
        check.tests = results
    return check
