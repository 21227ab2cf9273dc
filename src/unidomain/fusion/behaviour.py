"""A digest of the code that decides what fusion produces: part of every node id.

The package version alone does not change between development commits, so a run resumed after
a `git pull` would reuse nodes the old merge rules computed. The digest covers the source of the
packages a node's content depends on (fusion, the PDDL model, reader and writer, domain folders,
the embeddings that propose candidate pairs) as parsed syntax trees without docstrings, so
comments, docstrings and formatting leave node ids alone and any change to the code itself
recomputes the nodes. The trees are written out by
`_dump`, not `ast.dump`, which skips empty fields: `ast.dump` adds fields from one Python
version to the next (`type_params` in 3.12), and the shipped data/meta must keep its node ids
on every supported Python.
"""

from __future__ import annotations

import ast
import hashlib
from functools import cache
from pathlib import Path

import unidomain

# Packages under src/unidomain whose code decides a fused node's content.
BEHAVIOUR_PACKAGES = ("fusion", "pddl", "domains", "embeddings")
# Modules in those packages whose output a node already names: the numpy MiniLM computes the
# vectors of the model id in the node's settings, pinned to sentence-transformers' by
# tests/embeddings/test_embeddings_minilm.py.
NOT_BEHAVIOUR = frozenset({"embeddings/minilm.py"})


def _without_docstrings(tree: ast.Module) -> ast.Module:
    """`tree` with the docstring of the module and of every class and function removed
    (statements only are visited: expressions hold no definitions)."""
    stack: list[ast.AST] = [tree]
    while stack:
        node = stack.pop()
        body = getattr(node, "body", None)
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            assert isinstance(body, list)
            if (
                body
                and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant)
                and isinstance(body[0].value.value, str)
            ):
                node.body = body = body[1:] or [ast.Pass()]
        for name in ("body", "orelse", "finalbody", "handlers", "cases"):
            part = getattr(node, name, None)
            if isinstance(part, list):
                kinds = ast.stmt | ast.excepthandler | ast.match_case
                stack.extend(x for x in part if isinstance(x, kinds))
    return tree


def _dump(value: object) -> str:
    """A syntax tree as text, its empty (None or []) fields left out."""
    if isinstance(value, ast.AST):
        fields = ",".join(
            f"{k}={_dump(v)}"
            for k, v in ast.iter_fields(value)
            if v is not None and not (isinstance(v, list) and not v)
        )
        return f"{type(value).__name__}({fields})"
    if isinstance(value, list):
        return "[" + ",".join(_dump(v) for v in value) + "]"
    return repr(value)


def source_digest(files: list[tuple[str, str]]) -> str:
    """Digest of (relative path, source text) pairs: Python blind to comments, docstrings and
    layout; data files (word tables) as written."""
    h = hashlib.sha256()
    for rel, text in sorted(files):
        if rel.endswith(".py"):
            text = _dump(_without_docstrings(ast.parse(text, filename=rel)))
        h.update(rel.encode() + b"\0" + text.encode() + b"\0")
    return h.hexdigest()[:16]


@cache
def behaviour_digest() -> str:
    """The digest of this installation's fusion code (computed once per process)."""
    root = Path(unidomain.__file__).parent
    files = [
        (path.relative_to(root).as_posix(), path.read_text(encoding="utf-8"))
        for package in BEHAVIOUR_PACKAGES
        for pattern in ("*.py", "*.toml")
        for path in sorted((root / package).rglob(pattern))
        if path.relative_to(root).as_posix() not in NOT_BEHAVIOUR
    ]
    return source_digest(files)
