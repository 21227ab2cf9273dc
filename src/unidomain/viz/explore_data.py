"""What the explorer page shows, read from a stage's files on disk into one JSON-able dict.

Reads domain folders (PDDL + domain.meta.json), a fusion output (tree.json, nodes/), a
pretraining output (status.jsonl, keyframes/, domains/, failed/), an evaluation output
(results.json, plans/) and a planning run (summary.json, config.json); imports no stage above
`domains` (their JSON outputs are read instead).
"""

from __future__ import annotations

import base64
import io
import json
import re
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from unidomain.domains import DomainFolder, DomainMeta, is_domain_folder, read_domain_folder
from unidomain.errors import InputError
from unidomain.pddl.graph import OP, build_graph
from unidomain.pddl.model import Domain, Plan, PlanStep, Problem
from unidomain.pddl.reader import read_domain, read_problem
from unidomain.pddl.simulate import Simulator, parse_plan
from unidomain.pddl.writer import atom_text, operator_text, predicate_text
from unidomain.viz.layout import layout

KINDS = ("domain", "domains", "fusion", "pretrain", "eval", "plan")
ROLES = {"precondition": 0, "add": 1, "delete": 2}
THUMB = (120, 90)
MAX_ENERGY_POINTS = 800


def detect(path: Path) -> str:
    """Which kind of folder `path` is (one of KINDS); InputError when it is none of them."""
    if not path.is_dir():
        raise InputError(f"{path}: not a folder")
    if (path / "results.json").is_file():
        return "eval"
    if (path / "status.jsonl").is_file() and (path / "domains").is_dir():
        return "pretrain"
    if (path / "summary.json").is_file() and (
        (path / "plan.txt").is_file() or "plan" in _json(path / "summary.json")
    ):
        return "plan"  # a planning run, solved (plan.txt) or not
    if (path / "tree.json").is_file() and is_domain_folder(path):
        return "fusion"
    if is_domain_folder(path):
        return "domain"
    if any(is_domain_folder(p) for p in path.iterdir()):
        return "domains"
    raise InputError(
        f"{path}: not a domain folder, a folder of domain folders, a fusion output (tree.json), "
        "a pretraining output (status.jsonl + domains/), an evaluation output (results.json) "
        "or a planning run (summary.json with a plan)"
    )


def _json(path: Path) -> Any:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}:{exc.lineno}: not JSON ({exc.msg})") from None


def _jsonl(path: Path) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    if not path.is_file():
        return rows
    for lineno, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if line.strip():
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError as exc:
                raise InputError(f"{path}:{lineno}: not JSON ({exc.msg})") from None
    return rows


# ---------------------------------------------------------------- graph


def graph_section(
    folders: list[DomainFolder], merges: dict[str, list[dict[str, Any]]] | None = None
) -> dict[str, Any]:
    """Nodes, edges, layout, components and per-node details of the domains' knowledge graph.

    `merges` maps a predicate name or `op:<operator>` to the merge decisions that made it.
    """
    g = build_graph([f.domain for f in folders])
    ids = sorted(g.nodes)
    index = {n: i for i, n in enumerate(ids)}
    edges = sorted((index[u], index[v], ROLES.get(r, 0)) for u, v, r in g.edges(data="role"))
    pos, comp = layout(len(ids), [(a, b) for a, b, _ in edges])
    groups: list[str] = []
    verbs: list[str] = []
    kinds, group_of, verb_of, names = [], [], [], []
    details: list[dict[str, Any]] = []
    for node in ids:
        data = g.nodes[node]
        name = data["name"]
        is_op = data["kind"] == OP
        kinds.append(2 if is_op else (1 if data["negated"] else 0))
        names.append(f"not {name}" if data["negated"] else name)
        pddl, sources, group, skill = [], [], None, None
        for f in folders:
            meta = f.meta or DomainMeta()
            if is_op and name in f.domain.operators:
                pddl.append(operator_text(f.domain.operators[name]))
                info = meta.operators.get(name)
                if info:
                    sources += info.sources
                    skill = skill or (info.skill.to_json() if info.skill else None)
            elif not is_op and name in f.domain.predicates:
                pddl.append(predicate_text(f.domain.predicates[name], True))
                pinfo = meta.predicates.get(name)
                if pinfo:
                    sources += pinfo.sources
                    group = group or pinfo.group
        if len(folders) > 1:
            sources = sources or [f"{f.id}/{name}" for f in folders if _has(f, name, is_op)]
        group_of.append(_intern(groups, group) if not is_op else -1)
        verb_of.append(_intern(verbs, skill["verb"]) if skill else -1)
        key = f"op:{name}" if is_op else name
        entry: dict[str, Any] = {"pddl": "\n".join(dict.fromkeys(pddl))}
        if sources:
            entry["sources"] = sorted(set(sources))
        if skill:
            entry["skill"] = skill
        if len(folders) > 1 and data["domains"]:
            entry["domains"] = data["domains"].split(",")
        if merges and merges.get(key):
            entry["merges"] = merges[key]
        details.append(entry)
    verb_counts, basis = operator_verbs(folders)
    return {
        "verb_counts": verb_counts,
        "verb_basis": basis,
        "names": names,  # the page derives ids: `op:<name>` for operators, the name otherwise
        "kinds": kinds,
        "group": group_of,
        "verb": verb_of,
        "groups": groups,
        "verbs": verbs,
        "component": comp,
        "x": [round(float(v), 2) for v in pos[:, 0]] if len(ids) else [],
        "y": [round(float(v), 2) for v in pos[:, 1]] if len(ids) else [],
        "edges": [v for e in edges for v in e],
        "details": details,
        "stats": {
            "operators": sum(1 for k in kinds if k == 2),
            "predicates": len(
                {names[i].removeprefix("not ") for i, k in enumerate(kinds) if k < 2}
            ),
            "causal_edges": len(edges),
            "components": (max(comp) + 1) if comp else 0,
        },
    }


def operator_verbs(folders: list[DomainFolder]) -> tuple[dict[str, int], str]:
    """Operators per verb over every domain (an operator of two domains counts twice).

    The verb is the skill annotation's; an operator without one counts under its name's first
    word (camelCase and separators split).
    """
    counts: dict[str, int] = {}
    annotated = total = 0
    for f in folders:
        meta = f.meta or DomainMeta()
        for name in f.domain.operators:
            info = meta.operators.get(name)
            total += 1
            if info is not None and info.skill is not None:
                verb = info.skill.verb
                annotated += 1
            else:
                words = _WORD.findall(re.sub(r"([a-z])([A-Z])", r"\1_\2", name).lower())
                verb = words[0] if words else "?"
            counts[verb] = counts.get(verb, 0) + 1
    if annotated == total:
        basis = "skill annotation"
    elif annotated:
        basis = "skill annotation; the name's first word where none"
    else:
        basis = "the name's first word"
    return dict(sorted(counts.items())), basis


_WORD = re.compile(r"[a-z]+")


def _has(folder: DomainFolder, name: str, is_op: bool) -> bool:
    return name in (folder.domain.operators if is_op else folder.domain.predicates)


def _intern(table: list[str], value: str | None) -> int:
    if value is None:
        return -1
    if value not in table:
        table.append(value)
    return table.index(value)


# ---------------------------------------------------------------- plans


def simulate_steps(
    domain: Domain, problem: Problem, steps: Iterable[PlanStep], labels: list[str] | None = None
) -> dict[str, Any]:
    """A plan replayed with the project's simulator: the state after each step, first failure."""
    sim = Simulator(domain, problem)
    atoms: list[str] = []
    where: dict[str, int] = {}

    def ids(state: Iterable[Any]) -> list[int]:
        out = []
        for a in sorted(atom_text(x) for x in state):
            if a not in where:
                where[a] = len(atoms)
                atoms.append(a)
            out.append(where[a])
        return out

    init = ids(sim.state)
    out_steps: list[dict[str, Any]] = []
    failure = None
    for i, step in enumerate(steps):
        label = labels[i] if labels and i < len(labels) else str(step)
        reason, false = sim.check(step)
        if reason is not None:
            failure = {
                "step": i + 1,
                "reason": reason,
                "false": [str(x) for x in false],
            }
            out_steps.append({"label": label, "op": step.operator, "state": None})
            break
        before = set(sim.state)
        sim.apply(step)
        out_steps.append(
            {
                "label": label,
                "op": step.operator,
                "state": ids(sim.state),
                "add": sorted(atom_text(a) for a in sim.state - before),
                "del": sorted(atom_text(a) for a in before - sim.state),
            }
        )
    unmet = [str(x) for x in sim.unmet_goals()] if failure is None else []
    return {
        "atoms": atoms,
        "init": init,
        "goal": sorted(str(x) for x in problem.goal),
        "steps": out_steps,
        "failure": failure,
        "unmet": unmet,
    }


def _plan_steps(lines: list[str]) -> Plan:
    return parse_plan("\n".join(lines))


# ---------------------------------------------------------------- fusion


def _node_dirs(root: Path) -> dict[str, Path]:
    out = {}
    nodes = root / "nodes"
    if nodes.is_dir():
        for d in sorted(nodes.iterdir()):
            out[d.name.rsplit("-", 1)[-1]] = d
    return out


def fusion_section(root: Path, final: DomainFolder) -> tuple[dict[str, Any], dict[str, list]]:
    """The fusion tree (nodes, counts, decisions) and the merges that made each final node."""
    tree = _json(root / "tree.json")
    for key in ("leaves", "levels", "nodes"):
        if key not in tree:
            raise InputError(f"{root / 'tree.json'}: no '{key}' (not a fusion tree)")
    dirs = _node_dirs(root)
    final_meta = final.meta or DomainMeta()
    to_final: dict[str, dict[str, str]] = {"predicate": {}, "operator": {}}
    for name, p in final_meta.predicates.items():
        for s in p.sources:
            to_final["predicate"][s] = name
    for name, o in final_meta.operators.items():
        for s in o.sources:
            to_final["operator"][s] = name
    merges: dict[str, list[dict[str, Any]]] = {}
    nodes = []
    for rec in tree["nodes"]:
        report = rec.get("report", {})
        meta = None
        if rec["id"] in dirs and (dirs[rec["id"]] / "domain.meta.json").is_file():
            meta = _json(dirs[rec["id"]] / "domain.meta.json")
        decisions = _decisions(rec, meta, to_final, final, merges)
        nodes.append(
            {
                "id": rec["id"],
                "level": rec.get("level"),
                "left": rec.get("left"),
                "right": rec.get("right"),
                "mode": rec.get("mode"),
                "status": rec.get("status"),
                "predicates": rec.get("predicates"),
                "operators": rec.get("operators"),
                "merged_predicates": report.get("merged_predicates"),
                "merged_operators": report.get("merged_operators"),
                "checks_ok": (rec.get("checks") or {}).get("ok"),
                "tests": (rec.get("checks") or {}).get("tests", []),
                "notes": report.get("notes", []),
                "decisions": decisions,
            }
        )
    section = {
        "leaves": tree["leaves"],
        "levels": tree["levels"],
        "root": tree.get("root"),
        "nodes": nodes,
        "summary": tree.get("summary", {}),
        "config": tree.get("config", {}),
    }
    return section, merges


def _decisions(
    rec: dict[str, Any],
    meta: Any,
    to_final: dict[str, dict[str, str]],
    final: DomainFolder,
    merges: dict[str, list[dict[str, Any]]],
) -> list[dict[str, Any]]:
    """A tree node's decisions; each merge is also noted on the final node it became."""
    decisions = []
    report = rec.get("report", {})
    for kind in ("predicate", "operator"):
        for d in report.get(f"{kind}_decisions", []):
            entry = {"kind": kind, **{k: d.get(k) for k in _DECISION_KEYS}}
            decisions.append(entry)
            if d.get("verdict") != "merge" or not d.get("name"):
                continue
            target = _final_name(meta, kind, d["name"], to_final[kind], final)
            if target is None:
                continue
            note = {"node": rec["id"], "level": rec.get("level"), **entry}
            keys = [target, f"not {target}"] if kind == "predicate" else [f"op:{target}"]
            for key in keys:
                merges.setdefault(key, []).append(note)
    return decisions


_DECISION_KEYS = (
    "left", "right", "verdict", "name", "judge", "reason", "similarity", "certain", "evidence",
)  # fmt: skip


def _final_name(
    meta: Any, kind: str, name: str, to_final: dict[str, str], final: DomainFolder
) -> str | None:
    """The final node a merge at some tree node became: through the sources it holds there."""
    if meta is not None:
        table = meta.get("predicates" if kind == "predicate" else "operators", {})
        for s in table.get(name, {}).get("sources", []):
            if s in to_final:
                return to_final[s]
    # no node folder: the name itself, when the final domain has it
    have = final.domain.predicates if kind == "predicate" else final.domain.operators
    return name if name in have else None


# ---------------------------------------------------------------- pretraining


def _thumbnail(path: Path) -> str:
    from PIL import Image

    with Image.open(path) as img:
        img = img.convert("RGB")
        img.thumbnail(THUMB)
        buf = io.BytesIO()
        img.save(buf, format="JPEG", quality=72)
    return "data:image/jpeg;base64," + base64.b64encode(buf.getvalue()).decode("ascii")


def _frame_index(path: Path) -> int | None:
    m = re.search(r"(\d+)$", path.stem)
    return int(m.group(1)) if m else None


def pretrain_section(root: Path) -> tuple[dict[str, Any], list[DomainFolder]]:
    """Per demonstration: energy curve, keyframe thumbnails, rounds with tests, final status."""
    items = []
    passed: list[DomainFolder] = []
    for row in _jsonl(root / "status.jsonl"):
        item_id = row.get("id")
        if not isinstance(item_id, str):
            continue
        folder = root / row.get("folder", f"domains/{item_id}")
        kf = root / "keyframes" / item_id
        energies: list[float] = []
        window = None
        if (kf / "energy.json").is_file():
            e = _json(kf / "energy.json")
            energies = [float(v) for v in e.get("energies", [])]
            window = e.get("window")
        stride = max(1, -(-len(energies) // MAX_ENERGY_POINTS))
        keyframes = [
            {"frame": idx, "image": _thumbnail(png)}
            for png in sorted((kf / "keyframes").glob("*.png"))
            if (idx := _frame_index(png)) is not None
        ]
        rounds = _rounds(_jsonl(folder / "trace.jsonl"))
        result = _json(folder / "result.json") if (folder / "result.json").is_file() else {}
        domain_text = ""
        for name in ("domain.pddl", "domain.txt"):
            if (folder / name).is_file():
                domain_text = (folder / name).read_text(encoding="utf-8", errors="replace")
                break
        tests = {
            p.name: p.read_text(encoding="utf-8", errors="replace")
            for p in sorted((folder / "tests").glob("*.pddl"))
        }
        if row.get("status") == "passed" and is_domain_folder(folder):
            passed.append(read_domain_folder(folder))
        items.append(
            {
                "id": item_id,
                "status": row.get("status"),
                "instruction": _read(folder / "instruction.txt"),
                "energy": energies[::stride],
                "stride": stride,
                "frames": len(energies),
                "window": window,
                "keyframes": keyframes,
                "rounds": rounds,
                "result": result,
                "domain": domain_text,
                "tests": tests,
            }
        )
    summary = _json(root / "summary.json") if (root / "summary.json").is_file() else {}
    summary.pop("llm", None)
    return {"items": items, "summary": summary}, passed


def _rounds(trace: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each round of a demonstration's loop: verdict, tests with their outcome, verification."""
    rounds: dict[int, dict[str, Any]] = {}
    for rec in trace:
        r = rec.get("round")
        if not isinstance(r, int):
            continue
        entry = rounds.setdefault(r, {"round": r, "tests": [], "verification": None})
        if rec.get("kind") == "round":
            entry.update({k: rec.get(k) for k in _ROUND_KEYS})
        elif rec.get("stage") == "solve":
            entry["tests"] = [
                {k: t.get(k) for k in ("test", "status", "cost", "plan", "reason")}
                for t in rec.get("tests", [])
            ]
        elif rec.get("stage") == "verification":
            entry["verification"] = {k: rec.get(k) for k in ("test", "valid", "violations", "note")}
        elif rec.get("stage") == "static_checks":
            entry["diagnostics"] = [d.get("message") for d in rec.get("diagnostics", [])]
    return [rounds[k] for k in sorted(rounds)]


_ROUND_KEYS = (
    "passed", "score", "solved", "valid_tests", "invalid_tests", "failure_modes", "violations",
)  # fmt: skip


def _read(path: Path) -> str:
    return path.read_text(encoding="utf-8").strip() if path.is_file() else ""


# ---------------------------------------------------------------- evaluation

_NEEDS = re.compile(r"\sneeds\s(.*)$")
_LITERAL = re.compile(r"\((?:not \()?[^()]*\)\)?")


def _resolve(base: Path, value: Any) -> Path | None:
    if not isinstance(value, str) or not value:
        return None
    p = Path(value)
    for candidate in (p, base / p, base.parent / p):
        if candidate.exists():
            return candidate
    return None


def eval_section(root: Path) -> tuple[dict[str, Any], Path | None]:
    """Per class SR, SPL, OR; per task the plan, states in the reference world, first failure."""
    res = _json(root / "results.json")
    if not isinstance(res, dict) or "tasks" not in res:
        raise InputError(f"{root / 'results.json'}: no 'tasks' (not an evaluation output)")
    settings = res.get("settings", {})
    suite = _resolve(root, settings.get("suite"))
    tasks = []
    for t in res["tasks"]:
        plan_file = root / "plans" / f"{t['id']}.plan"
        plan_lines = (
            [x for x in plan_file.read_text(encoding="utf-8").splitlines() if x.strip()]
            if plan_file.is_file()
            else []
        )
        failure = t.get("failure")
        false = []
        if failure and failure.get("reason"):
            m = _NEEDS.search(failure["reason"])
            if m:
                false = _LITERAL.findall(m.group(1))
        world = None
        if suite is not None:
            wdir = suite / t.get("class", "") / t["id"] / "world"
            if (wdir / "domain.pddl").is_file() and (wdir / "problem.pddl").is_file():
                world = _world_states(wdir, t.get("steps", []), false)
        tasks.append(
            {
                "id": t["id"],
                "class": t.get("class"),
                "success": t.get("success"),
                "cost": t.get("cost"),
                "optimal_cost": t.get("optimal_cost"),
                "failure": failure,
                "false": false,
                "plan": plan_lines,
                "steps": t.get("steps", []),
                "world": world,
            }
        )
    section = {
        "method": res.get("method"),
        "aggregate": res.get("aggregate", {}),
        "per_class": res.get("per_class", {}),
        "tasks": tasks,
        "suite": str(suite) if suite else None,
    }
    return section, _resolve(root, settings.get("meta_dir"))


def _world_states(wdir: Path, steps: list[dict[str, Any]], false: list[str]) -> dict[str, Any]:
    """The reference world's state after each applied step; which claimed-false literals hold."""
    domain = read_domain(wdir / "domain.pddl")
    problem = read_problem(wdir / "problem.pddl")
    applied = [s["action"] for s in steps if s.get("action")]
    out = simulate_steps(domain, problem, _plan_steps(applied).steps, None)
    last = out["steps"][-1]["state"] if out["steps"] else out["init"]
    state = {out["atoms"][i] for i in (last or [])}
    # a false precondition is false in the state before the failing step
    out["checked_false"] = [
        {"literal": lit, "false_in_state": _false_in(lit, state)} for lit in false
    ]
    return out


def _false_in(lit: str, state: set[str]) -> bool:
    if lit.startswith("(not "):
        return lit[5:-1] in state
    return lit not in state


# ---------------------------------------------------------------- the page data


def collect(path: Path) -> dict[str, Any]:
    """Everything the page shows for folder `path` (any of KINDS)."""
    kind = detect(path)
    data: dict[str, Any] = {"kind": kind, "title": path.resolve().name, "source": str(path)}
    if kind == "domain":
        data["graph"] = graph_section([read_domain_folder(path)])
    elif kind == "domains":
        folders = [read_domain_folder(p) for p in sorted(path.iterdir()) if is_domain_folder(p)]
        data["graph"] = graph_section(folders)
    elif kind == "fusion":
        final = read_domain_folder(path)
        tree, merges = fusion_section(path, final)
        data["tree"] = tree
        data["graph"] = graph_section([final], merges)
    elif kind == "pretrain":
        section, passed = pretrain_section(path)
        data["pretrain"] = section
        if passed:
            data["graph"] = graph_section(passed)
    elif kind == "eval":
        section, meta_dir = eval_section(path)
        data["eval"] = section
        if meta_dir is not None and is_domain_folder(meta_dir):
            data["graph"] = graph_section([read_domain_folder(meta_dir)])
            data["plans"] = [
                {
                    "id": t["id"],
                    "title": f"{t['id']} ({'success' if t['success'] else 'failed'})",
                    **_graph_plan(t["plan"]),
                }
                for t in section["tasks"]
                if t["plan"]
            ]
    elif kind == "plan":
        data.update(_planning_run(path))
    return data


def _graph_plan(lines: list[str]) -> dict[str, Any]:
    try:
        steps = parse_plan("\n".join(lines)).steps
    except InputError:
        return {"steps": [{"label": x, "op": None, "state": None} for x in lines]}
    return {"steps": [{"label": str(s), "op": s.operator, "state": None} for s in steps]}


def _planning_run(root: Path) -> dict[str, Any]:
    summary = _json(root / "summary.json")
    config = _json(root / "config.json") if (root / "config.json").is_file() else {}
    task = config.get("task", {}) if isinstance(config, dict) else {}
    meta_dir = _resolve(root, task.get("meta_dir"))
    out: dict[str, Any] = {"run": {k: summary.get(k) for k in _RUN_KEYS}}
    out["run"]["instruction"] = task.get("instruction")
    graph_folder = meta_dir if meta_dir is not None and is_domain_folder(meta_dir) else None
    plan_domain = root / f"domain_{summary.get('plan_domain') or 'compact'}.pddl"
    domain = (
        read_domain(plan_domain)
        if plan_domain.is_file()
        else (read_domain_folder(graph_folder).domain if graph_folder else None)
    )
    if graph_folder is not None:
        out["graph"] = graph_section([read_domain_folder(graph_folder)])
    elif domain is not None:
        out["graph"] = graph_section([DomainFolder(plan_domain, domain)])
    lines = summary.get("plan") or []
    problem_file = root / "problem.pddl"
    words = {s.get("step"): s.get("words") for s in summary.get("skills", [])}
    if domain is not None and problem_file.is_file() and lines:
        steps = _plan_steps(lines).steps
        labels = [f"{s}  —  {words.get(i + 1) or ''}".rstrip(" —") for i, s in enumerate(steps)]
        sim = simulate_steps(domain, read_problem(problem_file), steps, labels)
        out["plans"] = [{"id": "plan", "title": f"plan ({len(steps)} steps)", **sim}]
    elif lines:
        out["plans"] = [{"id": "plan", "title": "plan", **_graph_plan(lines)}]
    return out


_RUN_KEYS = (
    "status", "cost", "grounding", "operators_kept", "operators_total", "llm_calls",
    "planner_time_s", "reason", "plan_domain",
)  # fmt: skip
