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
    assert n.tokens("the flying one goes to 4, -2")[:3] in (["the", "flying", "camera"],
                                                            ["the", "flying", "robot"])
    ground = n.tokens("ground bot, go to landmark 7")[:2]  # one of the UGV's "ground ..." names
    assert ground[0] == "ground" and " ".join(ground) in library.robots["ugv"].aliases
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


@pytest.fixture(scope="module")
def fleet_norm(library) -> Normalizer:
    return Normalizer({a for r in library.robots.values() for a in r.aliases})


@pytest.mark.parametrize(("text", "expected"), [
    # a decimal comma right before a unit of length, or after an axis label of a pair
    ("drone take off to 2,5 m", ["drone", "take", "off", "to", "2.5", "m"]),
    ("at a height of 3,5 meters", ["at", "a", "height", "of", "3.5", "meters"]),
    ("x = -3,5 and y = 2", ["x", "=", "-3.5", "and", "y", "=", "2"]),
    ("x = 5,5 and y = -2,5", ["x", "=", "5.5", "and", "y", "=", "-2.5"]),
    # a comma between two values stays a comma
    ("fly to 3,4 at 5 m", ["fly", "to", "3", ",", "4", "at", "5", "m"]),
    ("x=3,y=4", ["x", "=", "3", ",", "y", "=", "4"]),
    ("go to (2,5) at 3 m", ["go", "to", "(", "2", ",", "5", ")", "at", "3", "m"]),
    ("x,y = 3,4", ["x", ",", "y", "=", "3", ",", "4"]),
])
def test_decimal_commas(fleet_norm: Normalizer, text: str, expected: list[str]) -> None:
    assert fleet_norm.tokens(text) == expected


@pytest.mark.parametrize(("words", "expected"), [
    (["two", "hundred", "and", "fifty"], ["250"]),
    (["one", "hundred", "fifty", "five"], ["155"]),
    (["three", "hundred"], ["300"]),
    (["hundred"], ["100"]),
    (["two", "hundred", "and", "also"], ["200", "and", "also"]),
])
def test_hundreds(words: list[str], expected: list[str]) -> None:
    assert numbers_from_words(words) == expected


def test_hundreds_of_centimetres(fleet_norm: Normalizer) -> None:
    assert fleet_norm.tokens("at two hundred and fifty centimetres")[-2:] == ["2.5", "m"]


def test_arrows_are_to_after_a_robot_and_then_between_steps(fleet_norm: Normalizer) -> None:
    assert fleet_norm.tokens("uav takeoff 2m -> goto (1, 1) -> land") == [
        "uav", "takeoff", "2", "m", ",", "then", "go", "to", "(", "1", ",", "1", ")", ",",
        "then", "land"]
    assert fleet_norm.tokens("go to (1,1) -> (2,2)")[7:] == [",", "then", "go", "to", "(", "2",
                                                             ",", "2", ")"]
    assert fleet_norm.tokens("ugv: goal (1,1) → wait 3s => return to start").count("then") == 2
    assert fleet_norm.tokens("rover -> digit 6") == ["rover", "to", "digit", "6"]
    assert fleet_norm.tokens("ugv -> uav_loc") == ["ugv", "to", "uav", "location"]
    assert fleet_norm.tokens("uav -> 3,4 -> land") == ["uav", "to", "3", ",", "4", ",",
                                                        "then", "land"]


@pytest.mark.parametrize(("text", "point"), [
    ("fly to 3 east 4 north", ["(", "3", ",", "4", ")"]),
    ("fly to 4 east 3 south", ["(", "4", ",", "-3", ")"]),
    ("go to east 5, north -2", ["(", "5", ",", "-2", ")"]),
    ("fly to 3 m north and 4 m west of the arena origin", ["(", "-4", ",", "3", ")"]),
])
def test_compass_coordinates_in_the_arena_frame(fleet_norm: Normalizer, text: str,
                                                 point: list[str]) -> None:
    assert fleet_norm.tokens(text)[-5:] == point


@pytest.mark.parametrize("text", ["fly 3 m east", "fly 3 m east and 4 m north", "fly to 3 m east",
                                  "fly to 3 east 4 north of the car", "fly east 5 m"])
def test_moves_from_the_robot_stay_relative(fleet_norm: Normalizer, text: str) -> None:
    assert "(" not in fleet_norm.tokens(text)


@pytest.mark.parametrize(("text", "expected"), [
    ("car to negative 1.5, positive 3", ["car", "to", "-1.5", ",", "3"]),
    ("wait there half minute", ["wait", "there", "0.5", "minute"]),
    ("take off to one and a half metres", ["take", "off", "to", "1.5", "metres"]),
    ("drone: wp (7, 7) @ 5m", ["drone", ":", "waypoint", "(", "7", ",", "7", ")", "at", "5",
                               "m"]),
    ("go @5 m", ["go", "at", "5", "m"]),
    ("cmd: takeoff; target_alt: 6m", ["takeoff", "to", "an", "altitude", "of", "6", "m"]),
    ("MAV_CMD_NAV_TAKEOFF alt 8 m", ["take", "off", "altitude", "8", "m"]),
    ("WP1 (2,2) WP2 (4,-3)", ["waypoint", "(", "2", ",", "2", ")", "waypoint", "(", "4", ",",
                              "-3", ")"]),
    ("ugv nav to landmark 4", ["ugv", "go", "to", "landmark", "4"]),
    ("send a nav2 goal to the ugv", ["send", "a", "goal", "to", "the", "ugv"]),
    ("uav return-to-home", ["uav", "return", "to", "home"]),
    ("arm and take off to 3 m", ["take", "off", "to", "3", "m"]),
    ("arm, takeoff 3m", ["takeoff", "3", "m"]),
    ("drone arm + takeoff", ["drone", "takeoff"]),
    ("drone: land in place and disarm", ["drone", ":", "land", "in", "place"]),
    ("uav, spin up and go to hover at 1.5 m", ["uav", ",", "take", "off", "to", "1.5", "m"]),
    ("effectuate a research of the number 9", ["search", "the", "number", "9"]),
    ("carry out searching of the digit 5", ["search", "the", "digit", "5"]),
    ("the uav carry out take-off", ["the", "uav", "take", "off"]),
    ("ugv: stop and wait 20 seconds", ["ugv", ":", "wait", "20", "seconds"]),
    ("stop", ["stop"]),
    ("robot arm, take off", ["robot", "arm", ",", "take", "off"]),  # an arm is no arming
    ("uav disarm", ["uav", "disarm"]),
    # translated English
    ("it searches after the number 4", ["it", "searches", "for", "the", "number", "4"]),
    ("the drone must mount at 6 meters", ["the", "drone", "must", "climb", "at", "6", "meters"]),
    ("it comes back to its point of departure", ["it", "comes", "back", "to", "the", "start"]),
    ("flies to (4, 6) and after lands.", ["flies", "to", "(", "4", ",", "6", ")", "and", "then",
                                          "lands", "."]),
    ("takes off, after it flies to (2, 2).", ["takes", "off", ",", "then", "it", "flies", "to",
                                              "(", "2", ",", "2", ")", "."]),
    ("ugv.hold(10)", ["ugv", "hold", "10", "seconds"]),
    ("land where it touched down", ["land", "where", "it", "landed"]),
])
def test_engineers_and_translated_phrases(fleet_norm: Normalizer, text: str,
                                          expected: list[str]) -> None:
    assert fleet_norm.tokens(text) == expected


def test_after_that_opens_a_clause_stays(fleet_norm: Normalizer) -> None:
    # "after it lands, ..." and "land after it finds 1" say when, not "then"
    assert "then" not in fleet_norm.tokens("go to (1,1), after it lands, the car goes to it")
    assert "then" not in fleet_norm.tokens("land after it finds the number 1")


def test_a_heading_that_names_another_robot_is_kept(fleet_norm: Normalizer) -> None:
    # the guard refuses it; dropped as a heading, the order would go to one of ours
    assert fleet_norm.tokens("quadruped: goto (1, 2)")[:2] == ["quadruped", ":"]
    assert fleet_norm.tokens("manipulator: goto (1, 2)")[:2] == ["manipulator", ":"]
    assert fleet_norm.tokens("note: uav land")[0] == "uav"
    assert fleet_norm.tokens("cmd: land") == ["land"]


def test_landmark_nouns_shares_and_asides(library) -> None:
    from multibot.nlu.parser import SemanticParser

    tokens = SemanticParser(library).normalizer.tokens
    assert tokens("go to numbered pad 5") == ["go", "to", "marker", "5"]
    assert tokens("board 1, tag 9") == ["marker", "1", ",", "marker", "9"]
    assert tokens("the tag") == ["the", "tag"]  # no digit after it: left as it is
    assert "30" not in tokens("battery at 30 percent") and "10" not in tokens("10% left")
    assert tokens("no rush") == [] and tokens("that'd be perfect")[:2] == ["that", "would"]
    assert tokens("eye in the sky, land")[:2] == ["the", "drone"]


def test_radio_digits_and_digits_said_one_by_one(library) -> None:
    from multibot.nlu.parser import SemanticParser

    tokens = SemanticParser(library).normalizer.tokens
    assert tokens("grid tree, fower") == ["point", "3", ",", "4"]
    assert tokens("two decimal fife metres")[:1] == ["2.5"]
    assert tokens("climb to one fife metres") == ["climb", "to", "15", "metres"]  # not (1, 5)
    assert tokens("fly to the tree") == ["fly", "to", "the", "tree"]  # a tree, not a 3
    assert tokens("fly to one five") == ["fly", "to", "1", "5"]
