"""Commands pasted from documents: marks, greetings, bookkeeping numbers, numbered lists."""

from __future__ import annotations

import pytest

from multibot.domain.errors import RefusalError
from multibot.nlu.document import marked_not_to_run, plain_text
from multibot.nlu.parser import SemanticParser


@pytest.fixture(scope="module")
def parser(library) -> SemanticParser:
    return SemanticParser(library)


def codes(parser: SemanticParser, command: str) -> list[tuple]:
    return [(t.robot, t.task, t.params) for t in parser.parse(command)]


def test_ordinary_commands_pass_unchanged() -> None:
    for command in ("drone, fly to (-4 | 3) at 2 m.", "hello there", "fly to 3/4",
                    "take off to 2. Then fly to 3 3", "Hi robot! Make the drone take off"):
        assert plain_text(command) == command


def test_marks_greetings_and_bookkeeping_go() -> None:
    assert plain_text("**Step 1:** UAV take off to `3.5` m") == "Step 1:  UAV take off to  3.5  m"
    assert plain_text("Hi team,\n\ncan the drone land?\n\nThanks,\nAnna") == "can the drone land?"
    assert "14" not in plain_text("Test plan v2.3, run 14: drone takeoff to 4 m.")
    assert plain_text("1. UAV take off 2. UAV fly to (3, 3)") == "UAV take off . UAV fly to (3, 3)"
    assert plain_text("go to (3, 3)\n2. land").startswith("go to (3, 3)")  # no marker in (3, 3)
    assert plain_text("ugv | drive to | (7, -6)") == "ugv drive to (7, -6)"
    assert plain_text("~~drone: search for number 4~~").strip() == ""


@pytest.mark.parametrize(("command", "expected"), [
    ("robot | task | target\nuav | takeoff | 4 m\nuav | search | 2\nugv | goto number | 2",
     [("uav", "takeoff", {"altitude": 4.0}), ("uav", "searchNum", {"number": 2}),
      ("ugv", "goToNum", {"number": 2})]),  # the takeoff and the car's step were lost
    ("Hi team,\n\nplan:\n1. UAV take off\n2. UAV fly to (3, 3)\n\nBest,\nAnna",
     [("uav", "takeoff", {}), ("uav", "goToPoint", {"x": 3.0, "y": 3.0})]),
    ("Step 1: car to (-4, -4) | Step 2: car waits 10 s",
     [("ugv", "goPosition", {"x": -4.0, "y": -4.0}), ("ugv", "hold", {"seconds": 10.0})]),
    ("car -> number 9 (drone already mapped it) - drone: land",
     [("ugv", "goToNum", {"number": 9}), ("uav", "land", {})]),  # the car's step was lost
])
def test_pasted_plans(parser: SemanticParser, command: str, expected: list) -> None:
    assert codes(parser, command) == expected


@pytest.mark.parametrize("command", [
    "DRAFT - do not run\n1. drone take off\n2. drone fly to (3, 3)",
    "任务清单（草稿，请勿执行）：1. 无人机起飞",
    "Hi team, the run with the car to (4, 4) is cancelled for today. Best, Anna",
])
def test_plans_not_to_run_are_refused(parser: SemanticParser, command: str) -> None:
    with pytest.raises(RefusalError):
        parser.parse(command)
    assert marked_not_to_run(command) or "cancelled" in command
