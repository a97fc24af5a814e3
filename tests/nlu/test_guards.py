"""What the parser refuses before guessing: unreadable text, robots not ours, unread pieces."""

import pytest

from multibot.core.validate import validate_tasks
from multibot.domain.errors import RefusalError
from multibot.nlu.guards import known_word, unreadable
from multibot.nlu.normalize import _english_words
from multibot.nlu.parser import SemanticParser


def test_known_words_tolerate_typos_but_not_gibberish():
    english = _english_words()
    for word in ("waypoint", "dives", "hurries", "wiht", "riides"):
        assert known_word(word, frozenset(), english), word
    assert known_word("hve", frozenset({"have"}), english)
    assert not known_word("cav", frozenset({"have"}), english)
    for word in ("asdf", "qwer", "xqzt", "zorblax", "kjhg"):
        assert not known_word(word, frozenset(), english), word


def test_unreadable_tokens():
    english = _english_words()
    assert unreadable(["fly", "to", "~"], frozenset(), english) == "~"
    assert unreadable(["fly", "拍"], frozenset(), english) == "拍"
    assert unreadable(["fly", "to", "(", "3", ",", "4", ")"], frozenset(), english) is None


@pytest.fixture(scope="module")
def parser(library):
    return SemanticParser(library)


def codes(parser, library, text, context=None):
    return [str(t) for t in validate_tasks(parser.parse(text, context), library)]


@pytest.mark.parametrize("text,reason", [
    ("the submarine dives to 3, 3", "unknown robot 'submarine'"),
    ("the robot dog walks to 1,1", "unknown robot 'dog'"),
    ("the zorblax flies to 2,2", "cannot read 'zorblax'"),
    ("the blender flies to 2,2", "unknown robot 'blender'"),
    ("drone3 flies to 2,2", "there is no drone 3"),
    ("cY<p~|Z7", "cannot read"),
    ("fly 3 metres north", "relative moves"),
    ("fly the drone 3 meters to the left", "relative moves"),
    ("go left 2 m", "relative moves"),
    ("UAV, move 2 m up", "relative moves"),
    ("rover, drive backwards 3 metres", "relative moves"),
    ("drone go up 2 m", "relative moves"),
    ("car, turn left then go to number 3", "relative moves"),
    ("bring the digit 4 to the car", "cannot carry"),
    ("the UAV flies to 3,4 and then paints the wall", "no robot has the skill"),
    ("fly to (3, 4) and then whatever works", "not understood"),
])
def test_refusals_say_why(parser, library, text, reason):
    with pytest.raises(RefusalError, match=reason):
        codes(parser, library, text)


def test_a_refusal_quotes_the_values_typed(parser, library):
    with pytest.raises(RefusalError) as exc:
        codes(parser, library, "the drone flies to (2, -6) and paints it at 8 m")
    assert "(2, -6)" in exc.value.reason or "8 m" in exc.value.reason
    assert "(3, 4)" not in exc.value.reason and "5 meters" not in exc.value.reason


@pytest.mark.parametrize("text,expected", [
    ("the UAV searches for 5 the car goes to 1,1",
     ["uav.searchNum(number=5)", "ugv.goPosition(x=1.0, y=1.0)"]),
    ("the UAV flies to 3,4 and then returns to the start",
     ["uav.goToPoint(x=3.0, y=4.0)", "uav.returnToStart()"]),
    ("go to (1,1), then (2,2), then (3,3)",
     ["uav.goToPoint(x=1.0, y=1.0)", "uav.goToPoint(x=2.0, y=2.0)", "uav.goToPoint(x=3.0, y=3.0)"]),
    ("goToNum 9", ["ugv.goToNum(number=9)"]),
    ("searchNum(3)", ["uav.searchNum(number=3)"]),
    ("goPosition(-6, -2)", ["ugv.goPosition(x=-6.0, y=-2.0)"]),
    ("uav1 take off", ["uav.takeoff()"]),
    ("the drone lands after searching for 3", ["uav.searchNum(number=3)", "uav.land()"]),
    ("land the drone at (2, 3)", ["uav.goToPoint(x=2.0, y=3.0)", "uav.land()"]),
    ("car, wait for half a minute", ["ugv.hold(seconds=30.0)"]),
])
def test_readings(parser, library, text, expected):
    assert codes(parser, library, text) == expected


def test_hold_without_a_duration_asks_for_one(parser, library):
    with pytest.raises(RefusalError, match="how long"):
        codes(parser, library, "drone, hover in place")


@pytest.mark.parametrize("text,expected", [
    ("UGV drive right under the drone, please", ["ugv.goToUavLoc()"]),  # "right" = directly
    ("car go right now to 3,3", ["ugv.goPosition(x=3.0, y=3.0)"]),
    ("rover to #2", ["ugv.goToNum(number=2)"]),
])
def test_right_as_an_adverb_and_a_hash_number_are_read(parser, library, text, expected):
    assert codes(parser, library, text) == expected


@pytest.mark.parametrize("text", ["car drive to", "fly to, please", "驾驶到",
                                  "drone fly to 3,3 and the car drive to"])
def test_a_move_that_does_not_say_where_is_refused(parser, library, text):
    with pytest.raises(RefusalError, match="does not say where"):
        codes(parser, library, text)


def test_a_robot_number_in_words_is_an_index_too(parser, library):
    with pytest.raises(RefusalError, match="there is no drone 2"):
        codes(parser, library, "drone two flies to 3,3")
    assert codes(parser, library, "take off the drone two meters") == ["uav.takeoff(altitude=2.0)"]
