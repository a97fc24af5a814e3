"""Slot extraction: point notations, altitudes, digits."""

from __future__ import annotations

import pytest

from multibot.nlu.normalize import Normalizer
from multibot.nlu.slots import canonical_text, extract

NORM = Normalizer()


def slots_of(text: str):
    return extract(NORM.tokens(text))


@pytest.mark.parametrize(("text", "point"), [
    ("fly to (3, -4)", (3.0, -4.0, None)),
    ("fly to [3,-4]", (3.0, -4.0, None)),
    ("go to x = 1.5, y = -8", (1.5, -8.0, None)),
    ("go to x 8 y -1", (8.0, -1.0, None)),
    ("go to x: 7.2, y: -3.3", (7.2, -3.3, None)),
    ("coordinates 6.5, 2.", (6.5, 2.0, None)),
    ("point 3 and 4", (3.0, 4.0, None)),
    ("to three, minus one", (3.0, -1.0, None)),
    ("go to 4,4,3", (4.0, 4.0, 3.0)),
    ("（2，3）", (2.0, 3.0, None)),
    ("( 1 , -3 )", (1.0, -3.0, None)),
    ("x equals minus 3, y equals 5", (-3.0, 5.0, None)),
])
def test_points(text: str, point: tuple) -> None:
    tokens, slots = slots_of(text)
    assert list(slots.points.values()) == [point]
    assert "<p0>" in tokens


@pytest.mark.parametrize(("text", "alt"), [
    ("take off to 5 meters", 5.0), ("takeoff 1.5m", 1.5), ("altitude seven", 7.0),
    ("at a height of 8 metres", 8.0), ("z = 2", 2.0),
])
def test_altitudes(text: str, alt: float) -> None:
    _, slots = slots_of(text)
    assert list(slots.altitudes.values()) == [alt]
    assert not slots.numbers


def test_digits_are_what_remains() -> None:
    _, slots = slots_of("find the 7 and the 3, then fly to (1, 2) at 4 m")
    assert list(slots.numbers.values()) == [7, 3]
    assert list(slots.points.values()) == [(1.0, 2.0, None)]
    assert list(slots.altitudes.values()) == [4.0]


def test_numbers_joined_by_and_are_not_a_point_without_a_point_word() -> None:
    _, slots = slots_of("search for numbers 7 and 3")
    assert not slots.points
    assert list(slots.numbers.values()) == [7, 3]


def test_canonical_text_hides_the_values() -> None:
    tokens, _ = slots_of("fly to (9, -9) at 8 m then find 5")
    assert canonical_text(tokens) == "fly to (3, 4) at 5 meters then find 7"
