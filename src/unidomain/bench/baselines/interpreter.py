"""A sandboxed interpreter of Code-as-Policies programs: an `ast` walk, never exec or eval.

Only a small Python subset runs: constants, names, lists and tuples, arithmetic and
comparisons, `if`/`for`/`while`, assignments, helper functions (`def`, `return`) and calls of the
16 skill functions, `range`, `len` and `print` (ignored). Everything else is refused with a
reason: imports, attribute access (dunders included), `exec`, `eval`, classes, lambdas, `try`,
`with`; `open` is only the drawer skill, on an object of the scene (never a file). A step
budget stops endless loops and a depth limit stops deep recursion.
"""

from __future__ import annotations

import ast
import operator
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from unidomain.domains import SKILLS


@dataclass(frozen=True)
class SandboxLimits:
    """Budgets of one run (each default lives here only)."""

    max_steps: int = 20_000  # statements and expressions evaluated
    max_depth: int = 40  # nested helper-function calls
    max_calls: int = 500  # skill calls recorded
    max_sequence: int = 10_000  # longest list, string or range built


_MAX_INT = 10**15


class SandboxError(Exception):
    """The program does something the sandbox refuses, or runs out of budget."""


class _Return(Exception):
    def __init__(self, value: Any) -> None:
        self.value = value


class _Break(Exception):
    pass


class _Continue(Exception):
    pass


# `open` is the drawer skill here: it records a skill call on a scene object, never a file.
_ONE_ARGUMENT = {"open", "close", "fold", "scrunch", "press", "turn_on", "turn_off"}
_FORBIDDEN_NAMES = {
    "exec",
    "eval",
    "compile",
    "__import__",
    "globals",
    "locals",
    "getattr",
    "setattr",
    "delattr",
    "vars",
    "input",
    "breakpoint",
    "type",
    "object",
}
_BINOPS: dict[type, Callable[[Any, Any], Any]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.FloorDiv: operator.floordiv,
    ast.Mod: operator.mod,
}
_COMPARE: dict[type, Callable[[Any, Any], Any]] = {
    ast.Eq: operator.eq,
    ast.NotEq: operator.ne,
    ast.Lt: operator.lt,
    ast.LtE: operator.le,
    ast.Gt: operator.gt,
    ast.GtE: operator.ge,
    ast.In: lambda a, b: a in b,
    ast.NotIn: lambda a, b: a not in b,
}


@dataclass
class _Function:
    name: str
    params: list[str]
    body: list[ast.stmt]


@dataclass
class Interpreter:
    """Runs one program; `calls` are the skill calls it made, as (verb, object, target)."""

    objects: frozenset[str] = frozenset()
    limits: SandboxLimits = field(default_factory=SandboxLimits)
    calls: list[tuple[str, str | None, str | None]] = field(default_factory=list)
    steps: int = 0
    depth: int = 0
    module_env: dict[str, Any] = field(default_factory=dict)

    def run(self, code: str) -> list[tuple[str, str | None, str | None]]:
        """Interpret `code`; SandboxError says why it was refused or stopped."""
        try:
            tree = ast.parse(code, mode="exec")
        except SyntaxError as exc:
            raise SandboxError(f"syntax error on line {exc.lineno}: {exc.msg}") from None
        except (RecursionError, MemoryError, ValueError):
            raise SandboxError("the program is too deeply nested to read") from None
        try:
            self._block(tree.body, self.module_env)
        except _Return:
            raise SandboxError("'return' outside a function") from None
        except (_Break, _Continue):
            raise SandboxError("'break' or 'continue' outside a loop") from None
        except RecursionError:
            raise SandboxError("recursion too deep") from None
        except (TypeError, ValueError, ZeroDivisionError, IndexError, KeyError) as exc:
            raise SandboxError(f"runtime error: {type(exc).__name__}: {exc}") from None
        return list(self.calls)

    # -- bookkeeping -------------------------------------------------------------------------
    def _tick(self, node: ast.AST) -> None:
        self.steps += 1
        if self.steps > self.limits.max_steps:
            line = getattr(node, "lineno", "?")
            raise SandboxError(
                f"step budget of {self.limits.max_steps} used up at line {line} (an endless loop?)"
            )

    def _sized(self, value: Any) -> Any:
        if isinstance(value, int) and abs(value) > _MAX_INT:
            raise SandboxError(f"a number beyond {_MAX_INT}")
        if isinstance(value, (list, tuple, str, range)) and len(value) > self.limits.max_sequence:
            raise SandboxError(f"a sequence longer than {self.limits.max_sequence} items")
        return value

    # -- statements --------------------------------------------------------------------------
    def _block(self, body: list[ast.stmt], env: dict[str, Any]) -> None:
        for stmt in body:
            self._tick(stmt)
            handler = getattr(self, f"_s_{type(stmt).__name__}", None)
            if handler is None:
                raise SandboxError(_refusal(stmt))
            handler(stmt, env)

    def _s_Expr(self, node: ast.Expr, env: dict[str, Any]) -> None:
        self._eval(node.value, env)

    def _s_Pass(self, _node: ast.Pass, _env: dict[str, Any]) -> None:
        return None

    def _s_Break(self, _node: ast.Break, _env: dict[str, Any]) -> None:
        raise _Break

    def _s_Continue(self, _node: ast.Continue, _env: dict[str, Any]) -> None:
        raise _Continue

    def _s_Return(self, node: ast.Return, env: dict[str, Any]) -> None:
        raise _Return(self._eval(node.value, env) if node.value is not None else None)

    def _assign(self, target: ast.expr, value: Any, env: dict[str, Any]) -> None:
        if isinstance(target, ast.Name):
            _check_name(target.id)
            env[target.id] = value
        elif isinstance(target, (ast.Tuple, ast.List)):
            items = list(value)
            if len(items) != len(target.elts):
                raise SandboxError(f"line {target.lineno}: cannot unpack {len(items)} values")
            for t, v in zip(target.elts, items):
                self._assign(t, v, env)
        else:
            raise SandboxError(f"line {target.lineno}: only names can be assigned")

    def _s_Assign(self, node: ast.Assign, env: dict[str, Any]) -> None:
        value = self._eval(node.value, env)
        for target in node.targets:
            self._assign(target, value, env)

    def _s_AugAssign(self, node: ast.AugAssign, env: dict[str, Any]) -> None:
        if not isinstance(node.target, ast.Name) or type(node.op) not in _BINOPS:
            raise SandboxError(f"line {node.lineno}: unsupported augmented assignment")
        current = self._eval(node.target, env)
        env[node.target.id] = self._sized(
            _BINOPS[type(node.op)](current, self._eval(node.value, env))
        )

    def _s_If(self, node: ast.If, env: dict[str, Any]) -> None:
        self._block(node.body if self._eval(node.test, env) else node.orelse, env)

    def _loop_body(self, node: ast.For | ast.While, env: dict[str, Any]) -> bool:
        """Run the body once; False when it broke out."""
        try:
            self._block(node.body, env)
        except _Break:
            return False
        except _Continue:
            pass
        return True

    def _s_For(self, node: ast.For, env: dict[str, Any]) -> None:
        items = self._eval(node.iter, env)
        if not isinstance(items, (list, tuple, range, str)):
            raise SandboxError(f"line {node.lineno}: can only loop over lists, tuples or range")
        for item in items:
            self._tick(node)
            self._assign(node.target, item, env)
            if not self._loop_body(node, env):
                return
        self._block(node.orelse, env)

    def _s_While(self, node: ast.While, env: dict[str, Any]) -> None:
        while self._eval(node.test, env):
            self._tick(node)
            if not self._loop_body(node, env):
                return
        self._block(node.orelse, env)

    def _s_FunctionDef(self, node: ast.FunctionDef, env: dict[str, Any]) -> None:
        a = node.args
        if node.decorator_list or a.vararg or a.kwarg or a.kwonlyargs or a.defaults:
            raise SandboxError(f"line {node.lineno}: only plain positional parameters")
        _check_name(node.name)
        env[node.name] = _Function(node.name, [p.arg for p in a.args], node.body)

    # -- expressions -------------------------------------------------------------------------
    def _eval(self, node: ast.expr, env: dict[str, Any]) -> Any:
        self._tick(node)
        handler = getattr(self, f"_e_{type(node).__name__}", None)
        if handler is None:
            raise SandboxError(_refusal(node))
        return handler(node, env)

    def _e_Constant(self, node: ast.Constant, _env: dict[str, Any]) -> Any:
        if not isinstance(node.value, (str, int, float, bool, type(None))):
            raise SandboxError(f"line {node.lineno}: unsupported constant")
        return self._sized(node.value)

    def _e_Name(self, node: ast.Name, env: dict[str, Any]) -> Any:
        _check_name(node.id)
        if node.id in env:
            return env[node.id]
        if node.id in SKILLS or node.id in _BUILTINS:
            return node.id
        if node.id in self.objects:
            return node.id  # a bare object name stands for the object
        raise SandboxError(f"line {node.lineno}: unknown name '{node.id}'")

    def _e_List(self, node: ast.List, env: dict[str, Any]) -> Any:
        return self._sized([self._eval(e, env) for e in node.elts])

    def _e_Tuple(self, node: ast.Tuple, env: dict[str, Any]) -> Any:
        return tuple(self._eval(e, env) for e in node.elts)

    def _e_BinOp(self, node: ast.BinOp, env: dict[str, Any]) -> Any:
        op = _BINOPS.get(type(node.op))
        if op is None:
            raise SandboxError(f"line {node.lineno}: operator {type(node.op).__name__} refused")
        left, right = self._eval(node.left, env), self._eval(node.right, env)
        if isinstance(node.op, ast.Mult) and any(
            isinstance(x, (list, tuple, str)) for x in (left, right)
        ):
            count = right if isinstance(right, int) else left
            if isinstance(count, int) and count > self.limits.max_sequence:
                raise SandboxError(f"a sequence longer than {self.limits.max_sequence} items")
        return self._sized(op(left, right))

    def _e_UnaryOp(self, node: ast.UnaryOp, env: dict[str, Any]) -> Any:
        value = self._eval(node.operand, env)
        if isinstance(node.op, ast.Not):
            return not value
        if isinstance(node.op, ast.USub):
            return -value
        raise SandboxError(f"line {node.lineno}: operator {type(node.op).__name__} refused")

    def _e_BoolOp(self, node: ast.BoolOp, env: dict[str, Any]) -> Any:
        is_and = isinstance(node.op, ast.And)
        value: Any = is_and
        for item in node.values:
            value = self._eval(item, env)
            if bool(value) != is_and:
                return value
        return value

    def _e_Compare(self, node: ast.Compare, env: dict[str, Any]) -> Any:
        left = self._eval(node.left, env)
        for op, comp in zip(node.ops, node.comparators):
            right = self._eval(comp, env)
            if not _COMPARE[type(op)](left, right):
                return False
            left = right
        return True

    def _e_IfExp(self, node: ast.IfExp, env: dict[str, Any]) -> Any:
        return self._eval(node.body if self._eval(node.test, env) else node.orelse, env)

    def _e_Subscript(self, node: ast.Subscript, env: dict[str, Any]) -> Any:
        value = self._eval(node.value, env)
        index = self._eval(node.slice, env)
        if not isinstance(value, (list, tuple, str)) or not isinstance(index, int):
            raise SandboxError(f"line {node.lineno}: only integer indexing of lists and strings")
        return value[index]

    def _e_Call(self, node: ast.Call, env: dict[str, Any]) -> Any:
        if not isinstance(node.func, ast.Name):
            raise SandboxError(_refusal(node.func))
        if node.keywords:
            raise SandboxError(f"line {node.lineno}: keyword arguments are not supported")
        func = self._eval(node.func, env)
        args = [self._eval(a, env) for a in node.args]
        if isinstance(func, _Function):
            return self._call_function(func, args, node)
        if func in SKILLS and node.func.id not in env:
            return self._skill(func, args, node)
        if func in _BUILTINS and node.func.id not in env:
            return self._sized(_BUILTINS[func](*args))
        raise SandboxError(f"line {node.lineno}: '{node.func.id}' is not callable")

    def _call_function(self, func: _Function, args: list[Any], node: ast.Call) -> Any:
        if len(args) != len(func.params):
            raise SandboxError(
                f"line {node.lineno}: {func.name}() takes {len(func.params)} arguments"
            )
        self.depth += 1
        if self.depth > self.limits.max_depth:
            raise SandboxError(f"recursion deeper than {self.limits.max_depth} calls")
        local = {**self.module_env, **dict(zip(func.params, args))}
        try:
            self._block(func.body, local)
        except _Return as ret:
            return ret.value
        finally:
            self.depth -= 1
        return None

    def _skill(self, verb: str, args: list[Any], node: ast.Call) -> None:
        most = 1 if verb in _ONE_ARGUMENT else 2
        if not 1 <= len(args) <= most or not all(isinstance(a, str) for a in args):
            count = "one object name" if most == 1 else "one or two object names"
            raise SandboxError(f"line {node.lineno}: the skill {verb}() takes {count}")
        unknown = [a for a in args if self.objects and a not in self.objects]
        if unknown:
            raise SandboxError(
                f"line {node.lineno}: {verb}({', '.join(map(repr, args))}): "
                f"{unknown[0]!r} is not an object in the scene"
            )
        self.calls.append((verb, args[0], args[1] if len(args) > 1 else None))
        if len(self.calls) > self.limits.max_calls:
            raise SandboxError(f"more than {self.limits.max_calls} skill calls")


def _range(*args: Any) -> range:
    if not all(isinstance(a, int) for a in args) or not 1 <= len(args) <= 3:
        raise SandboxError("range() takes one to three integers")
    return range(*args)


def _len(value: Any) -> int:
    if not isinstance(value, (list, tuple, str, range)):
        raise SandboxError("len() of a list, tuple or string only")
    return len(value)


def _print(*_args: Any) -> None:
    return None


_BUILTINS: dict[str, Callable[..., Any]] = {"range": _range, "len": _len, "print": _print}


def _check_name(name: str) -> None:
    if name.startswith("__"):
        raise SandboxError(f"dunder name '{name}' refused")
    if name in _FORBIDDEN_NAMES:
        raise SandboxError(f"'{name}' is not allowed")


def _refusal(node: ast.AST) -> str:
    line = getattr(node, "lineno", "?")
    if isinstance(node, (ast.Import, ast.ImportFrom)):
        return f"line {line}: imports are not allowed"
    if isinstance(node, ast.Attribute):
        kind = "dunder attribute" if node.attr.startswith("__") else "attribute"
        return f"line {line}: {kind} access '.{node.attr}' is not allowed"
    return f"line {line}: {type(node).__name__} is not supported"


def run_policy(
    code: str, objects: Iterable[str] = (), limits: SandboxLimits | None = None
) -> list[tuple[str, str | None, str | None]]:
    """The skill calls a Code-as-Policies program makes; SandboxError when refused or stopped."""
    interp = Interpreter(frozenset(objects), limits or SandboxLimits())
    return interp.run(code)
