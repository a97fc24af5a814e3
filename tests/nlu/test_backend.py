"""The ``tuned`` backend behind the planner (registry, reply format, refusals, memory)."""

from __future__ import annotations

import json

import pytest

from multibot.core.planner import Planner
from multibot.core.rules import repair_message
from multibot.domain.language import Message, make_backend


@pytest.fixture(scope="module")
def backend(library):
    return make_backend("tuned", library)


def test_registered_and_valid_reply(backend) -> None:
    reply = json.loads(backend.complete([Message("system", "rules"),
                                         Message("user", "drone take off to 4 m")]))
    assert reply == {"tasks": [{"robot": "uav", "task": "takeoff", "params": {"altitude": 4.0}}]}


def test_limit_becomes_a_refusal_with_the_reason(backend) -> None:
    reply = json.loads(backend.complete([Message("user", "drone search for the number 12")]))
    assert reply["tasks"] == []
    assert "12" in reply["error"]


def test_reads_the_command_not_the_repair_turn(backend) -> None:
    msgs = [Message("user", "car go to (1, 2)"), Message("assistant", "junk"),
            repair_message("could not read the reply")]
    reply = json.loads(backend.complete(msgs))
    assert reply["tasks"] == [{"robot": "ugv", "task": "goPosition",
                               "params": {"x": 1.0, "y": 2.0}}]


def test_through_the_planner(library, backend) -> None:
    planner = Planner(library, backend)
    plan = planner.plan("The drone takes off and searches for digit nine, then the car goes to it.")
    assert [str(t) for t in plan.tasks] == ["uav.takeoff()", "uav.searchNum(number=9)",
                                            "ugv.goToNum(number=9)"]
    refused = planner.plan("the rover flies to (2, 3)")
    assert refused.tasks == () and "fly" in refused.error
    outside = planner.plan("fly the drone to (15, 2)")
    assert outside.tasks == () and "arena" in outside.error
