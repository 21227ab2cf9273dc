"""Fixtures of the bench tests: one small suite folder built once per session."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_testutil import build_small_suite


@pytest.fixture(scope="session")
def small_suite(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Five tasks (kitchen_01/02, blocks_01, desktop_01/02) written by the suite writer."""
    root = tmp_path_factory.mktemp("suite")
    costs = build_small_suite(root)
    assert costs == {
        "kitchen_01": 10,
        "kitchen_02": 10,
        "blocks_01": 4,
        "desktop_01": 3,
        "desktop_02": 2,
    }
    return root
