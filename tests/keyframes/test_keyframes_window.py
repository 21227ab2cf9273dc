"""The adaptive window rule, value by value at every step edge."""

from __future__ import annotations

import pytest

from unidomain.keyframes.window import adaptive_window, resolve_window


@pytest.mark.parametrize(
    ("length", "window"),
    [
        (0, 10),
        (1, 10),
        (100, 10),
        (101, 20),
        (150, 20),
        (151, 30),
        (200, 30),
        (201, 40),
        (500, 40),
        (501, 50),
        (700, 50),
        (701, 60),
        (900, 60),
        (901, 70),
        (1100, 70),
        (1101, 80),
        (10_000, 40 + 10 * ((10_000 - 501) // 200 + 1)),
    ],
)
def test_window_table(length: int, window: int) -> None:
    assert adaptive_window(length) == window


def test_window_grows_by_ten_every_two_hundred_frames() -> None:
    for length in range(501, 5000):
        assert adaptive_window(length) == 40 + 10 * ((length - 501) // 200 + 1)
    values = [adaptive_window(n) for n in range(0, 5000)]
    assert values == sorted(values)


def test_override_and_errors() -> None:
    assert resolve_window(1000, None) == adaptive_window(1000)
    assert resolve_window(1000, 3) == 3
    assert resolve_window(5, 0) == 0
    with pytest.raises(ValueError):
        adaptive_window(-1)
    with pytest.raises(ValueError):
        resolve_window(10, -2)
