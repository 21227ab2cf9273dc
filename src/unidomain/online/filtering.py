"""Operator filtering between the grounding passes: the compact domain O' = O_pre ∪ O_eff."""

from __future__ import annotations

from dataclasses import dataclass, replace

from unidomain.pddl.model import EQUALITY, Domain, Literal, Problem


@dataclass(frozen=True)
class Filtering:
    """Which operators the compact domain keeps and why."""

    predicates: tuple[str, ...]  # predicates the problem uses (declared in the domain)
    o_pre: tuple[str, ...]  # operators whose preconditions mention one of them
    o_eff: tuple[str, ...]  # operators whose effects mention one of them
    kept: tuple[str, ...]  # O_pre ∪ O_eff, sorted
    total: int

    def to_json(self) -> dict[str, object]:
        """The filtering record of summary.json."""
        return {
            "predicates": list(self.predicates),
            "o_pre": list(self.o_pre),
            "o_eff": list(self.o_eff),
            "kept": list(self.kept),
            "dropped": self.total - len(self.kept),
            "operators_total": self.total,
        }


def problem_predicates(problem: Problem) -> set[str]:
    """Every predicate named in the problem's initial state and goal."""
    names = {atom.predicate for atom in problem.init}
    names |= {lit.predicate for lit in problem.goal}
    names.discard(EQUALITY)
    return names


def _mentions(literals: frozenset[Literal], names: set[str]) -> bool:
    return any(lit.predicate in names for lit in literals)


def select_operators(domain: Domain, problem: Problem) -> Filtering:
    """O_pre and O_eff for the predicates `problem` uses (only those the domain declares)."""
    used = problem_predicates(problem) & set(domain.predicates)
    ops = sorted(domain.operators.values(), key=lambda o: o.name)
    o_pre = tuple(op.name for op in ops if _mentions(op.precondition, used))
    o_eff = tuple(op.name for op in ops if _mentions(op.effect, used))
    kept = tuple(sorted(set(o_pre) | set(o_eff)))
    return Filtering(tuple(sorted(used)), o_pre, o_eff, kept, len(domain.operators))


def compact_domain(domain: Domain, keep: tuple[str, ...], extra_predicates: set[str]) -> Domain:
    """The domain restricted to the operators `keep` and the predicates they (or the problem) use.

    Types and constants are kept whole: they cost the planner nothing.
    """
    operators = {name: domain.operators[name] for name in keep}
    names = set(extra_predicates)
    for op in operators.values():
        names |= op.predicates()
    predicates = {n: p for n, p in domain.predicates.items() if n in names}
    return domain.copy(operators=operators, predicates=predicates)


def filter_domain(domain: Domain, problem: Problem) -> tuple[Domain, Filtering]:
    """The compact domain for `problem` and the filtering record."""
    record = select_operators(domain, problem)
    return compact_domain(domain, record.kept, set(record.predicates)), record


def no_filtering(domain: Domain, problem: Problem) -> tuple[Domain, Filtering]:
    """The `--no-filtering` ablation: every operator is kept."""
    record = select_operators(domain, problem)
    return domain, replace(record, kept=tuple(sorted(domain.operators)))
