"""Prompt templates, one text file per stage (our own wording), loaded as package resources."""

from __future__ import annotations

from functools import cache
from importlib import resources


@cache
def load_prompt(name: str) -> str:
    """The text of prompt template `name` (e.g. `"fusion_judge_predicates"`; `.txt` optional)."""
    filename = name if name.endswith(".txt") else f"{name}.txt"
    resource = resources.files(__package__).joinpath(filename)
    if not resource.is_file():
        known = sorted(
            p.name for p in resources.files(__package__).iterdir() if p.name.endswith(".txt")
        )
        raise KeyError(f"no prompt template {filename!r}; known: {', '.join(known)}")
    return resource.read_text(encoding="utf-8")


def prompt_names() -> list[str]:
    """Names of every shipped prompt template, without `.txt`."""
    return sorted(
        p.name[:-4] for p in resources.files(__package__).iterdir() if p.name.endswith(".txt")
    )
