"""The ``similarity`` backend (the paper's MultiBotBERT baseline) with the packaged MiniLM."""

import json

import numpy as np
import pytest

from multibot.core.planner import Planner
from multibot.domain.tasks import Task
from multibot.llm import Message, make_backend
from multibot.llm.similarity import extract_numbers, mentioned_robots, split_clauses


@pytest.fixture(scope="module")
def planner(library):
    backend = make_backend("similarity", library)
    return Planner(library, backend, memory_turns=0)


def test_numbers_in_digits_and_words():
    assert extract_numbers("go to (3, -4.5) at five m, minus two") == [3, -4.5, 5, -2]
    assert extract_numbers("uav2 x1 no numbers, someone") == []
    assert extract_numbers("climb to 5m, x=-3") == [5, -3]


def test_robots_named_by_alias(library):
    assert mentioned_robots("the Drones and the car", library) == {"uav", "ugv"}
    assert mentioned_robots("ground vehicle, go", library) == {"ugv"}
    assert mentioned_robots("scary cartoon", library) == set()  # whole words only


def test_clauses_split_at_sequence_words():
    assert split_clauses("UAV finds 3 and then the car goes to 6; then land") == [
        "UAV finds 3", "the car goes to 6", "land"]
    assert split_clauses("UAV takes off and looks for 2") == ["UAV takes off and looks for 2"]


@pytest.mark.parametrize(("command", "tasks"), [
    ("the drone looks for the number 4",
     [Task("uav", "searchNum", {"number": 4})]),
    ("the car moves to (2.5, -3)", [Task("ugv", "goPosition", {"x": 2.5, "y": -3.0})]),
    ("UAV find number seven and then the car drives to the number 7",
     [Task("uav", "searchNum", {"number": 7}), Task("ugv", "goToNum", {"number": 7})]),
])
def test_nearest_example_and_slot_filling(planner, command, tasks):
    plan = planner.plan(command)
    assert plan.ok, plan.error
    assert list(plan.tasks) == tasks


def test_a_ground_robot_named_in_a_flying_command_is_refused(planner):
    plan = planner.plan("the car takes off to 5 meters")
    assert not plan.ok and "cannot fly" in plan.error


def test_missing_values_and_unmatched_commands_are_refused(planner, library):
    assert "no value for number" in planner.plan("the car drives to the number").error
    backend = make_backend("similarity", library, threshold=0.99)
    reply = json.loads(backend.complete([Message("user", "sing me a song")]))
    assert reply["tasks"] == [] and "no capability" in reply["error"]


def test_the_repair_turn_is_not_read_as_a_command(library):
    class Encoder:  # records what it was asked to embed
        seen: list = []

        def encode(self, texts):
            self.seen.extend(texts)
            return np.ones((len(texts), 2)) / np.sqrt(2)

    enc = Encoder()
    backend = make_backend("similarity", library, encoder=enc)
    enc.seen.clear()
    backend.complete([Message("user", "UAV take off"), Message("assistant", "x"),
                      Message("user", "Your answer was rejected: bad. Answer again.")])
    assert enc.seen == ["UAV take off"]
