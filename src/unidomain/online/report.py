"""The HTML report of one planned task: scene, problem, compact domain, plan and skills."""

from __future__ import annotations

import base64
import html
from pathlib import Path

from unidomain.files import atomic_write_text
from unidomain.online.pipeline import PlanTaskResult

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 60em; color: #222; }
pre { background: #f5f5f5; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
table { border-collapse: collapse; } td, th { border: 1px solid #ccc; padding: 0.3em 0.6em; }
img { max-width: 100%; border: 1px solid #ccc; } .note { color: #a40; }
"""


def _image_tag(path: Path | None) -> str:
    if path is None or not path.is_file():
        return "<p>(no scene image)</p>"
    kind = "jpeg" if path.suffix.lower() in (".jpg", ".jpeg") else "png"
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="scene" src="data:image/{kind};base64,{data}">'


def _file_block(folder: Path | None, name: str) -> str:
    if folder is None or not (folder / name).is_file():
        return f"<p>({html.escape(name)} was not written)</p>"
    return f"<pre>{html.escape((folder / name).read_text(encoding='utf-8'))}</pre>"


def render_report(
    result: PlanTaskResult,
    instruction: str,
    image: Path | None,
    validation: str,
    notes: list[str],
) -> str:
    """The report as one self-contained HTML page."""

    def esc(value: object) -> str:
        return "" if value is None else html.escape(str(value))

    rows = "\n".join(
        f"<tr><td>{s.step}</td><td><code>{esc(s.action)}</code></td><td>{esc(s.verb)}</td>"
        f"<td>{esc(s.object)}</td><td>{esc(s.target)}</td><td>{esc(s.words)}</td></tr>"
        for s in result.skills
    )
    repairs = "".join(
        f"<li>after {esc(r.after)}: {esc(r.what)}<ul>"
        + "".join(f"<li><code>{esc(d)}</code></li>" for d in r.details)
        + "</ul></li>"
        for r in result.repairs
    )
    out = result.output
    problem_file = "problem.pddl" if out and (out / "problem.pddl").is_file() else ""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8"><title>unidomain plan</title>',
        f"<style>{_STYLE}</style></head><body>",
        "<h1>Online task plan</h1>",
        f"<p><b>Instruction:</b> {esc(instruction)}</p>",
        *(f'<p class="note">{esc(n)}</p>' for n in notes),
        f"<p><b>Status:</b> {esc(result.status.value)}; cost {esc(result.cost)}; "
        f"grounding {esc(result.grounding)}; {result.llm_calls} LLM call(s); "
        f"operators kept {result.operators_kept} of {result.operators_total}; "
        f"{esc(validation)}</p>",
        f"<h2>Repair calls</h2><ul>{repairs}</ul>" if repairs else "",
        "<h2>Scene</h2>",
        _image_tag(image),
        "<h2>Plan and skill commands</h2>",
        "<table><tr><th>#</th><th>action</th><th>skill</th><th>object</th><th>target</th>"
        f"<th>in words</th></tr>\n{rows}</table>",
        "<h2>Problem</h2>",
        _file_block(out, problem_file or "problem_oracle.pddl"),
        "<h2>Compact domain</h2>",
        _file_block(out, "domain_compact.pddl"),
        "</body></html>",
    ]
    return "\n".join(parts) + "\n"


def write_report(
    path: Path,
    result: PlanTaskResult,
    instruction: str,
    image: Path | None,
    validation: str,
    notes: list[str],
) -> Path:
    """Write the HTML report atomically and return its path."""
    atomic_write_text(path, render_report(result, instruction, image, validation, notes))
    return path
