"""Checks after every fusion node: PDDL checks, no dangling predicate, unique operators,
provenance conserved, and the input atomic domains' test problems still solve."""

from __future__ import annotations

import os
from collections import Counter
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field, replace
from typing import Any

from unidomain.fusion.merge import FusedDomain
from unidomain.fusion.predicates import rename_problem
from unidomain.pddl.checks import check_domain
from unidomain.pddl.model import EQUALITY, Domain, Problem
from unidomain.planner import Limits, solve

TestSet = Mapping[str, list[tuple[str, Problem]]]  # leaf id -> (test file name, problem)


@dataclass
class NodeCheck:
    """The outcome of the checks of one node."""

    problems: list[str] = field(default_factory=list)
    tests: list[dict[str, Any]] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Whether every check passed."""
        return not self.problems

    def to_json(self) -> dict[str, Any]:
        """JSON form."""
        return {"ok": self.ok, "problems": self.problems, "tests": self.tests}


def used_predicates(domain: Domain) -> set[str]:
    """Predicates some operator mentions."""
    return {
        lit.predicate
        for op in domain.operators.values()
        for lit in op.literals()
        if lit.predicate != EQUALITY
    }


def structural_problems(fused: FusedDomain, children: list[FusedDomain]) -> list[str]:
    """Everything wrong with a fused domain that needs no planner."""
    out: list[str] = []
    dom = fused.domain
    out += [f"check: {d.message} [{d.code}]" for d in check_domain(dom) if d.is_error]
    used = used_predicates(dom)
    for name in sorted(used - set(dom.predicates)):
        out.append(f"dangling predicate: '{name}' is used but not declared")
    for name in sorted(set(dom.predicates) - used):
        info = fused.meta.predicates.get(name)
        if info and set(info.sources) & fused.used_sources:
            out.append(
                f"dangling predicate: '{name}' is no longer used by any operator, "
                "though its sources were"
            )
    sources: list[tuple[str, list[list[str]], list[list[str]]]] = [
        (
            "predicate",
            [i.sources for i in fused.meta.predicates.values()],
            [i.sources for c in children for i in c.meta.predicates.values()],
        ),
        (
            "operator",
            [i.sources for i in fused.meta.operators.values()],
            [i.sources for c in children for i in c.meta.operators.values()],
        ),
    ]
    for kind, table, child_tables in sources:
        have: Counter[str] = Counter(s for srcs in table for s in set(srcs))
        want: Counter[str] = Counter(s for srcs in child_tables for s in set(srcs))
        for src in sorted(set(want) - set(have)):
            out.append(f"lost {kind}: source '{src}' is in no {kind} of the fused domain")
        for src, n in sorted(have.items()):
            if n > 1:
                out.append(f"duplicated {kind}: source '{src}' is in {n} {kind}s")
    n_children = sum(len(c.domain.operators) for c in children)
    if len(dom.operators) > n_children:
        out.append(f"{len(dom.operators)} operators from {n_children}: operators were invented")
    if set(dom.operators) != set(fused.meta.operators) or set(dom.predicates) != set(
        fused.meta.predicates
    ):
        out.append("metadata and domain name different predicates or operators")
    for leaf, renames in sorted(fused.renames.items()):
        for orig, r in sorted(renames.items()):
            pred = dom.predicates.get(r.name)
            if pred is None or pred.arity != len(r.order):
                out.append(
                    f"rename of {leaf}/{orig} points at '{r.name}', which is not a "
                    f"predicate of that arity"
                )
    return out


def smoke_tests(
    fused: FusedDomain, tests: TestSet, config: str = "lama-first", limits: Limits | None = None
) -> tuple[list[str], list[dict[str, Any]]]:
    """Solve every stored test problem of the atomic domains below `fused`, renamed."""
    limits = limits or Limits(time_s=30.0, memory_mb=2048)
    jobs = [
        (
            leaf,
            name,
            replace(rename_problem(problem, fused.renames[leaf]), domain_name=fused.domain.name),
        )
        for leaf in fused.leaves
        for name, problem in tests.get(leaf, [])
    ]
    # Each solve is a planner subprocess, so threads give real parallelism.
    with ThreadPoolExecutor(max_workers=max(1, min(4, os.cpu_count() or 1))) as pool:
        outcomes = list(pool.map(lambda job: solve(fused.domain, job[2], config, limits), jobs))
    problems: list[str] = []
    results: list[dict[str, Any]] = []
    for (leaf, test_name, _), res in zip(jobs, outcomes):
        results.append(
            {
                "leaf": leaf,
                "test": test_name,
                "status": res.status.value,
                "plan_length": len(res.plan) if res.plan else None,
            }
        )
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
    planner_config: str = "lama-first",
) -> NodeCheck:
    """Every check of one node; `tests` None skips the planner smoke test."""
    check = NodeCheck(structural_problems(fused, children))
    if tests is not None and check.ok:
        problems, results = smoke_tests(fused, tests, planner_config)
        check.problems += problems
        check.tests = results
    return check
