"""The semantic parser: deterministic resolution (labels set by hand) and end to end."""

from __future__ import annotations

import pytest

from multibot.domain.errors import RefusalError
from multibot.domain.tasks import Task
from multibot.nlu.parser import Piece, SemanticParser


@pytest.fixture(scope="module")
def parser(library) -> SemanticParser:
    return SemanticParser(library)


def labelled(parser: SemanticParser, command: str, labels: list[str]) -> list[Piece]:
    pieces = parser.pieces(command)
    assert len(pieces) == len(labels), [p.text for p in pieces]
    for p, lab in zip(pieces, labels, strict=True):
        p.label = lab
    return pieces


def codes(tasks: list[Task]) -> list[tuple]:
    return [(t.robot, t.task, t.params) for t in tasks]


def test_reference_takes_the_searched_number(parser: SemanticParser) -> None:
    pieces = labelled(parser, "the drone finds 5, then the car goes there", ["SEARCH", "REF"])
    assert codes(parser.resolve(pieces)) == [("uav", "searchNum", {"number": 5}),
                                             ("ugv", "goToNum", {"number": 5})]


def test_subordinate_search_takes_the_number_of_the_main_clause(parser) -> None:
    pieces = labelled(parser, "car go to number 8 after the drone has found it",
                      ["SEARCH", "NUMGO"])
    assert codes(parser.resolve(pieces)) == [("uav", "searchNum", {"number": 8}),
                                             ("ugv", "goToNum", {"number": 8})]


def test_restated_search_is_not_repeated(parser: SemanticParser) -> None:
    pieces = labelled(parser, "search for 3, and once it has found it, drive the car to 3",
                      ["SEARCH", "SEARCH", "NUMGO"])
    assert [t.task for t in parser.resolve(pieces)] == ["searchNum", "goToNum"]


def test_vocative_names_the_subject(parser: SemanticParser) -> None:
    pieces = labelled(parser, "car, go to where the drone is", ["NONE", "UNDER"])
    assert codes(parser.resolve(pieces)) == [("ugv", "goToUavLoc", {})]
    pieces = labelled(parser, "take off to 2 m, fly to (4, 4), drone", ["TAKEOFF", "POINT", "NONE"])
    assert codes(parser.resolve(pieces)) == [("uav", "takeoff", {"altitude": 2.0}),
                                             ("uav", "goToPoint", {"x": 4.0, "y": 4.0})]


def test_altitude_piece_joins_the_takeoff(parser: SemanticParser) -> None:
    pieces = labelled(parser, "drone lift off and climb to 2.5 metres", ["TAKEOFF", "NONE"])
    assert codes(parser.resolve(pieces)) == [("uav", "takeoff", {"altitude": 2.5})]


def test_subject_is_inherited(parser: SemanticParser) -> None:
    pieces = labelled(parser, "the rover drives to (1, 1) then goes under the drone",
                      ["POINT", "UNDER"])
    assert codes(parser.resolve(pieces)) == [("ugv", "goPosition", {"x": 1.0, "y": 1.0}),
                                             ("ugv", "goToUavLoc", {})]


@pytest.mark.parametrize(("command", "labels"), [
    ("the car takes off", ["TAKEOFF"]),
    ("rover, fly to (2, 3)", ["NONE", "POINT"]),
    ("the drone picks up the box", ["UNKNOWN"]),
    ("hello there", ["NONE"]),
    ("the drone goes under the car", ["UNDER"]),
])
def test_refusals(parser: SemanticParser, command: str, labels: list[str]) -> None:
    with pytest.raises(RefusalError):
        parser.resolve(labelled(parser, command, labels))


def test_library_examples_end_to_end(parser: SemanticParser, library) -> None:
    """Every example of the competency library parses to its task codes."""
    for ex in library.examples():
        got = codes(parser.parse(ex.command))
        want = [(t.robot, t.task, {k: float(v) if k != "number" else v
                                   for k, v in t.params.items()}) for t in ex.tasks]
        assert got == want, ex.command


@pytest.mark.parametrize(("command", "expected"), [
    ("Drone, find the 7 and the 3.", [("uav", "searchNum", {"number": 7}),
                                      ("uav", "searchNum", {"number": 3})]),
    ("Before the car moves to (5, 5), take off the drone.",
     [("uav", "takeoff", {}), ("ugv", "goPosition", {"x": 5.0, "y": 5.0})]),
    ("quadcopter fly to (-4, 4), after that the rover drives to (-4, 3)",
     [("uav", "goToPoint", {"x": -4.0, "y": 4.0}), ("ugv", "goPosition", {"x": -4.0, "y": 3.0})]),
])
def test_end_to_end(parser: SemanticParser, command: str, expected: list[tuple]) -> None:
    assert codes(parser.parse(command)) == expected


def test_unknown_skill_refuses_the_whole_command(parser: SemanticParser) -> None:
    with pytest.raises(RefusalError):
        parser.parse("UAV, find the number 4 and then pick it up.")


@pytest.mark.parametrize(("command", "expected"), [
    ("don't take off, just fly to (2, 3)", [("uav", "goToPoint", {"x": 2.0, "y": 3.0})]),
    ("The drone shouldn't take off; the car goes to (1, 1)",
     [("ugv", "goPosition", {"x": 1.0, "y": 1.0})]),
    ("Drone, search for No. 4", [("uav", "searchNum", {"number": 4})]),
    ("drone search numbers 1, 2 and 3", [("uav", "searchNum", {"number": n}) for n in (1, 2, 3)]),
    ("drone: takeoff to 6", [("uav", "takeoff", {"altitude": 6.0})]),
    ("the drone flies to (4, -4), after that the car moves to it",
     [("uav", "goToPoint", {"x": 4.0, "y": -4.0}), ("ugv", "goToUavLoc", {})]),
])
def test_negation_and_notations(parser: SemanticParser, command: str, expected: list) -> None:
    assert codes(parser.parse(command)) == expected


@pytest.mark.parametrize(("command", "expected"), [
    # a task code's two values without a comma are a point, not two digits
    ("goToPoint 2 5 with the drone", [("uav", "goToPoint", {"x": 2.0, "y": 5.0})]),
    ("goPosition -1 -2", [("ugv", "goPosition", {"x": -1.0, "y": -2.0})]),
    # "with the car" names who does it, not what it goes to
    ("goToUavLoc with the car", [("ugv", "goToUavLoc", {})]),
    ("drive under the quadcopter with the rover", [("ugv", "goToUavLoc", {})]),
    # "also" inside one action does not split it
    ("the car drives to 1 1, then the drone flies also to 1 1",
     [("ugv", "goPosition", {"x": 1.0, "y": 1.0}), ("uav", "goToPoint", {"x": 1.0, "y": 1.0})]),
    ("用小车去(1,2)", [("ugv", "goPosition", {"x": 1.0, "y": 2.0})]),
])
def test_codes_with_a_robot_also_and_use(parser: SemanticParser, command: str,
                                         expected: list) -> None:
    assert codes(parser.parse(command)) == expected


RTS = [("uav", "returnToStart", {}), ("ugv", "returnToStart", {})]


@pytest.mark.parametrize(("command", "expected"), [
    # two robots as one subject: each does it (the first one was lost as a vocative)
    ("the drone and the car return to start", RTS),
    ("Drone and car, both return to start position please.", RTS),
    ("both robots go home", RTS),
    ("both robots go home: car first, then the drone", RTS[::-1]),
    # a robot named after another's step, with or without values: its own step
    ("drone to 2 2, car 3 3", [("uav", "goToPoint", {"x": 2.0, "y": 2.0}),
                               ("ugv", "goPosition", {"x": 3.0, "y": 3.0})]),
    ("the drone flies to 3 3, then the car", [("uav", "goToPoint", {"x": 3.0, "y": 3.0}),
                                              ("ugv", "goPosition", {"x": 3.0, "y": 3.0})]),
    # not a joint subject: the drone is what the car goes under
    ("go under the drone and the car goes to 3 3",
     [("ugv", "goToUavLoc", {}), ("ugv", "goPosition", {"x": 3.0, "y": 3.0})]),
    ("get under the drone, rover", [("ugv", "goToUavLoc", {})]),
])
def test_every_robot_named_gets_its_step(parser: SemanticParser, command: str,
                                         expected: list) -> None:
    assert codes(parser.parse(command)) == expected


@pytest.mark.parametrize("command", [
    "uav and ugv both take off to 3 m",  # the ground robot's takeoff was dropped
    "the drone takes off, and the car",
    "Car needs to fly over obstacle.",
    "Rover, drive out to the car park by the main gate.",  # drove under the drone
    "the car goes there",  # no place said before: not the drone's
    "drone fly out of the window",  # took off
    "in the air",
])
def test_nothing_unasked_moves(parser: SemanticParser, command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)


@pytest.mark.parametrize(("command", "expected"), [
    # the robot named in a negation is who the next order is for (the drone flew)
    ("car do not move yet... ok, go ahead, drive to (0,4)", [("ugv", "goPosition",
                                                              {"x": 0.0, "y": 4.0})]),
    # the point of a hold and a hold said inside another step were lost
    ("hover at (2,2) for 10 seconds", [("uav", "goToPoint", {"x": 2.0, "y": 2.0}),
                                       ("uav", "hold", {"seconds": 10.0})]),
    ("fly to (1,1) hover 10 seconds then land", [("uav", "goToPoint", {"x": 1.0, "y": 1.0}),
                                                 ("uav", "hold", {"seconds": 10.0}),
                                                 ("uav", "land", {})]),
    # waypoints after a robot's name, in the order said (one was lost, two were reversed)
    ("uav: (1,1), then (2,2), then land", [("uav", "goToPoint", {"x": 1.0, "y": 1.0}),
                                           ("uav", "goToPoint", {"x": 2.0, "y": 2.0}),
                                           ("uav", "land", {})]),
    ("uav (1,1) then go to (2,2)", [("uav", "goToPoint", {"x": 1.0, "y": 1.0}),
                                    ("uav", "goToPoint", {"x": 2.0, "y": 2.0})]),
    ("land the uav, then the ugv drives to where it touched down",
     [("uav", "land", {}), ("ugv", "goToUavLoc", {})]),
    ("the drone finds 5, once it has found it the car goes there",
     [("uav", "searchNum", {"number": 5}), ("ugv", "goToNum", {"number": 5})]),
    ("The drone flies until the point (4, 6) and after lands.",
     [("uav", "goToPoint", {"x": 4.0, "y": 6.0}), ("uav", "land", {})]),
])
def test_no_step_lost_or_reordered(parser: SemanticParser, command: str, expected: list) -> None:
    assert codes(parser.parse(command)) == expected


def test_a_duration_no_step_uses_is_refused(parser: SemanticParser) -> None:
    with pytest.raises(RefusalError, match="10 s"):
        parser.parse("fly to 3 3 in 10 seconds")


@pytest.mark.parametrize("command", [
    "the car goes to number uh five or nine",  # went to both
    "无人机飞到 x=3",  # took off to 3 m
    "uh drone whats your battery level",  # took off
    "car run over the drone lmao",  # drove under the drone
])
def test_unclear_values_and_asks_refuse(parser: SemanticParser, command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)


def test_digits_said_one_by_one_are_one_value(parser: SemanticParser) -> None:
    # flew to (1, 5); 15 m is then refused by the Clue Core's limits
    assert codes(parser.parse("Drone, Control, take off and climb to one fife metres, over.")) == [
        ("uav", "takeoff", {"altitude": 15.0})]
