"""The Code-as-Policies interpreter: programs of skill calls run, everything else is refused."""

from __future__ import annotations

import pytest

from unidomain.bench.baselines.interpreter import SandboxError, SandboxLimits, run_policy

OBJECTS = {"green_drawer", "pen", "stapler", "desk", "red_block", "blue_block"}


def test_loops_conditionals_and_helpers() -> None:
    code = """
def move(thing, source, target):
    pick_up(thing, source)
    put_down(thing, target)

def unstack_all(blocks):
    if len(blocks) == 0:
        return 0
    pick_up(blocks[0])
    put_down(blocks[0], desk)
    return 1 + unstack_all(blocks[1:] if False else [])

open("green_drawer")
for i, thing in [(0, "pen"), (1, "stapler")]:
    if thing == "pen" and i == 0:
        move(thing, "desk", "green_drawer")
    else:
        pick_up(thing)
        put_down(thing, green_drawer)
n = 0
while n < 2:
    n += 1
close(green_drawer)
count = unstack_all(["red_block"])
"""
    assert run_policy(code, OBJECTS) == [
        ("open", "green_drawer", None),
        ("pick_up", "pen", "desk"),
        ("put_down", "pen", "green_drawer"),
        ("pick_up", "stapler", None),
        ("put_down", "stapler", "green_drawer"),
        ("close", "green_drawer", None),
        ("pick_up", "red_block", None),
        ("put_down", "red_block", "desk"),
    ]


@pytest.mark.parametrize(
    ("code", "message"),
    [
        ("import os\nos.system('true')", "imports are not allowed"),
        ("from subprocess import run", "imports are not allowed"),
        ("x = ().__class__.__bases__", "dunder attribute access"),
        ("x = 'pen'.upper()", "attribute access"),
        ("__import__('os')", "dunder name"),
        ("x = __builtins__", "dunder name"),
        ("open('/etc/passwd')", "not an object in the scene"),
        ("open('/etc/passwd', 'r')", "takes one object name"),
        ("exec('pick_up(1)')", "'exec' is not allowed"),
        ("eval('1 + 1')", "'eval' is not allowed"),
        ("getattr(pen, 'x')", "'getattr' is not allowed"),
        ("while True:\n    pass", "step budget"),
        ("i = 0\nwhile i >= 0:\n    i += 1", "step budget"),
        ("for i in range(10 ** 9):\n    pass", "Pow"),
        ("def f(n):\n    return f(n + 1)\nf(0)", "recursion deeper"),
        ("def f():\n    g()\ndef g():\n    f()\nf()", "recursion deeper"),
        ("x = [0] * 100000000", "a sequence longer"),
        ("x = 2\nwhile True:\n    x = x * x", "a number beyond"),
        ("f = lambda: 1", "Lambda is not supported"),
        ("class A:\n    pass", "ClassDef is not supported"),
        ("try:\n    pass\nexcept Exception:\n    pass", "Try is not supported"),
        ("with x:\n    pass", "With is not supported"),
        ("x = " + "-" * 100000 + "1", "too deeply nested"),
        ("pick_up(", "syntax error"),
        ("pick_up(banana)", "unknown name 'banana'"),
    ],
)
def test_refused(code: str, message: str) -> None:
    with pytest.raises(SandboxError, match=message):
        run_policy(code, OBJECTS)


def test_step_budget_is_a_setting() -> None:
    code = "for i in range(50):\n    pick_up(pen)\n    put_down(pen)"
    assert len(run_policy(code, OBJECTS)) == 100
    with pytest.raises(SandboxError, match="step budget of 100"):
        run_policy(code, OBJECTS, SandboxLimits(max_steps=100))
