"""Text normalisation: punctuation, spelling, number words."""

from __future__ import annotations

import pytest

from multibot.nlu.normalize import Normalizer, damerau_levenshtein, numbers_from_words


@pytest.fixture(scope="module")
def norm() -> Normalizer:
    return Normalizer({"drone", "rover", "ground robot"})


@pytest.mark.parametrize(("text", "expected"), [
    ("Dron serch for nubmer 3", ["drone", "search", "for", "number", "3"]),
    ("rovr drvie to the posiiton", ["rover", "drive", "to", "the", "position"]),
    ("UAV go to （2，3）。", ["uav", "go", "to", "(", "2", ",", "3", ")", "."]),
    ("x equals minus 3", ["x", "equals", "-3"]),
    ("(\u22122.5, 4.0)", ["(", "-2.5", ",", "4.0", ")"]),
    ("the drone takes of, then", ["the", "drone", "takes", "off", ",", "then"]),
    ("drone take-off now", ["drone", "takeoff", "now"]),
    ("ugv goto 2", ["ugv", "go", "to", "2"]),
    ("the drone's position", ["the", "drone", "position"]),
    ("uav takeoff 1.5m", ["uav", "takeoff", "1.5", "m"]),
])
def test_tokens(norm: Normalizer, text: str, expected: list[str]) -> None:
    assert norm.tokens(text) == expected


def test_english_words_are_not_corrected(norm: Normalizer) -> None:
    # "cart" and "spot" are words of their own, not typos of "car" / "stop"
    assert norm.tokens("the cart goes to the spot") == ["the", "cart", "goes", "to", "the", "spot"]


@pytest.mark.parametrize(("words", "expected"), [
    (["three", "point", "five"], ["3.5"]),
    (["minus", "four"], ["-4"]),
    (["negative", "2"], ["-2"]),
    (["twenty", "five"], ["25"]),
    (["thirteen"], ["13"]),
    (["fly", "to", "point", "3"], ["fly", "to", "point", "3"]),
    (["minus", "minus"], ["minus", "minus"]),
])
def test_number_words(words: list[str], expected: list[str]) -> None:
    assert numbers_from_words(words) == expected


def test_damerau_levenshtein_counts_a_swap_as_one() -> None:
    assert damerau_levenshtein("nubmer", "number") == 1
    assert damerau_levenshtein("dron", "drone") == 1
    assert damerau_levenshtein("car", "rover") > 2


def test_hesitations_chat_words_and_item_markers(library) -> None:
    from multibot.nlu.normalize import Normalizer

    n = Normalizer({a for r in library.robots.values() for a in r.aliases})
    assert n.tokens("um okay so the drone should uh take off lol") == [
        "okay", "so", "the", "drone", "should", "take", "off"]
    assert n.tokens("can u launch, alt 8 m") == ["can", "you", "launch", ",", "altitude", "8",
                                                 "m"]
    # an item marker's number is no value: "1)", "Step 2:", a heading without a domain word
    assert n.tokens("1) The drone takes off. 2) It flies to (2, 2).") == [
        "the", "drone", "takes", "off", ".", "it", "flies", "to", "(", "2", ",", "2", ")", "."]
    assert n.tokens("Lab sheet, step 1: the UAV lands") == ["the", "uav", "lands"]
    assert n.tokens("uav: land") == ["uav", ":", "land"]  # a robot's name is no heading
    assert n.tokens("go to (3, 4) then land")[3:6] == ["3", ",", "4"]
    assert n.tokens("take off to one and a half metres")[-2:] == ["1.5", "metres"]


def test_the_flying_one_is_a_robot_not_a_number(library) -> None:
    from multibot.nlu.normalize import Normalizer

    n = Normalizer({a for r in library.robots.values() for a in r.aliases})
    assert n.tokens("the flying one goes to 4, -2")[:3] == ["the", "flying", "robot"]
    assert n.tokens("ground bot, go to landmark 7")[:2] == ["ground", "robot"]
    assert "1" in n.tokens("go to number one")


def test_courtesy_compound_numbers_compass_points_and_the_centre(library) -> None:
    from multibot.nlu.normalize import Normalizer

    n = Normalizer({a for r in library.robots.values() for a in r.aliases})
    assert n.tokens("hover for forty-five seconds, por favor") == ["hover", "for", "45",
                                                                   "seconds", ","]
    assert n.tokens("x equal to 2.5") == ["x", "equals", "2.5"]
    assert n.tokens("the position seven east, one north")[-5:] == ["(", "7", ",", "1", ")"]
    assert n.tokens("go 3 m east") == ["go", "3", "m", "east"]  # no point word: relative
    assert n.tokens("fly to the very centre") == ["fly", "to", "(", "0", ",", "0", ")"]
    assert "(" not in n.tokens("in the middle of the mission")
    assert n.tokens("go to the number the drone found") == ["go", "to", "it"]
    assert n.tokens("ugv, rtb") == ["ugv", ",", "return", "to", "base"]


def test_other_units_become_metres(library) -> None:
    from multibot.nlu.normalize import Normalizer

    n = Normalizer({a for r in library.robots.values() for a in r.aliases})
    assert n.tokens("take off to 250 cm")[-2:] == ["2.5", "m"]
    assert n.tokens("climb to 40 feet")[-2:] == ["12.19", "m"]  # then above the ceiling
    assert n.tokens("fly 3 km north")[1:3] == ["3000", "m"]
    assert n.tokens("hover for a minute and a half")[-2:] == ["1.5", "minutes"]
    assert n.tokens("fly to 0,0 at half a metre")[-2:] == ["0.5", "metre"]
