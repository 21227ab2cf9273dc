"""Executors: every batch (keyframes, pretrain, plan-batch, eval) runs its items through one.

`EXECUTORS` is the registry (`{name: factory}`) beside the `Executor` protocol; the CLI's
`--executor` choices and help come from it. `local` needs nothing; `ray` needs the `[ray]`
extra and is imported only when chosen.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from unidomain.executors.base import (
    Done,
    Executor,
    ExecutorOptions,
    Work,
    WorkerContext,
    WorkerLost,
)
from unidomain.registry import Registry

__all__ = [
    "EXECUTORS",
    "Done",
    "Executor",
    "ExecutorOptions",
    "Work",
    "WorkerContext",
    "WorkerLost",
    "executor_help",
    "make_executor",
]


def local(options: ExecutorOptions) -> Executor:
    """Local process pool; the default, nothing extra to install"""
    from unidomain.executors.local import LocalExecutor

    return LocalExecutor(options)


def ray(options: ExecutorOptions) -> Executor:
    """Ray cluster (--address HOST:PORT, or auto); needs the [ray] extra"""
    from unidomain.executors.ray_executor import RayExecutor

    return RayExecutor(options)


EXECUTORS: Registry[Callable[[ExecutorOptions], Executor]] = Registry(
    "executor", {"local": local, "ray": ray}
)


def make_executor(options: ExecutorOptions | None = None, **overrides: Any) -> Executor:
    """The executor `options.name` names (InputError listing the known ones)."""
    from dataclasses import replace

    options = replace(options or ExecutorOptions(), **overrides)
    factory = EXECUTORS.lookup(options.name, "--executor")
    return factory(options)


def executor_help() -> str:
    """`--executor` help text from the registry."""
    return EXECUTORS.help("Where the batch's items run:")
