"""Clause segmentation and execution order."""

from __future__ import annotations

import pytest

from multibot.nlu.segment import segment


def pieces(text: str) -> list[str]:
    return [" ".join(p) for p in segment(text.split())]


@pytest.mark.parametrize(("text", "expected"), [
    ("take off then fly to <p0>", ["take off", "fly to <p0>"]),
    ("find <n0> ; after that the car goes there", ["find <n0>", "the car goes there"]),
    ("car go to <n0> after the drone has found it", ["the drone has found it", "car go to <n0>"]),
    ("once the drone has found <n0> , send the car there",
     ["the drone has found <n0>", "send the car there"]),
    ("before the car moves to <p0> , take off", ["take off", "the car moves to <p0>"]),
    ("drive to <p0> before the drone takes off", ["drive to <p0>", "the drone takes off"]),
    ("search for <n0> , and once it has found it , drive to <n1>",
     ["search for <n0>", "it has found it", "drive to <n1>"]),
    ("first take off , then search , finally land", ["take off", "search", "land"]),
    ("drone , take off and fly to <p0>", ["drone", "take off", "fly to <p0>"]),
    ("the car rolls next to <n0>", ["the car rolls next to <n0>"]),
    ("the drone goes and finds <n0>", ["the drone goes finds <n0>"]),
    ("the drone takes off looking for <n0>", ["the drone takes off", "looking for <n0>"]),
    ("as soon as it has taken off , fly to <p0>", ["it has taken off", "fly to <p0>"]),
])
def test_segment(text: str, expected: list[str]) -> None:
    assert pieces(text) == expected


def test_empty_and_filler_only() -> None:
    assert segment([]) == []
    assert segment(["please", ",", "now", "."]) == []
