"""Fleet phrases of the tuned parser: named and ordinal robots, both/all, parallel cues."""

import pytest

from multibot.domain.competency import default_library
from multibot.domain.fleet import fleet_names, parse_fleet


@pytest.fixture(scope="module")
def plan():
    from multibot.core.planner import make_planner

    planner = make_planner("tuned", default_library().for_fleet(
        fleet_names(parse_fleet("uav=2,ugv=2"))), memory_turns=0)

    def run(command):
        out = planner.plan(command)
        assert out.error is None, out.error
        return [(t.robot, t.task, t.after) for t in out.tasks]

    return run


def test_a_robot_named_by_number_or_ordinal(plan):
    assert plan("drone 2 takes off") == [("uav2", "takeoff", None)]
    assert plan("the second car goes to point 3, 4") == [("ugv2", "goPosition", None)]


def test_both_and_all_mean_one_task_per_robot_at_the_same_time(plan):
    assert plan("both drones look for number 5") == [("uav1", "searchNum", ()),
                                                     ("uav2", "searchNum", ())]
    assert [r for r, _, _ in plan("all robots return to start")] == ["uav1", "uav2", "ugv1",
                                                                     "ugv2"]


def test_while_and_at_the_same_time_run_the_robots_in_parallel(plan):
    assert plan("the first drone looks for 5 while the second drone looks for 6") == [
        ("uav1", "searchNum", ()), ("uav2", "searchNum", ())]
    assert plan("drone 1 searches for 3, at the same time car 2 goes to 1, 1") == [
        ("uav1", "searchNum", ()), ("ugv2", "goPosition", ())]


def test_a_sequence_stays_a_sequence_and_one_uav_one_ugv_sites_are_as_before(plan):
    assert plan("the drone looks for 3 then the car goes to number 3") == [
        ("uav", "searchNum", None), ("ugv", "goToNum", None)]
    from multibot.core.planner import make_planner

    plain = make_planner("tuned", default_library(), memory_turns=0)
    out = plain.plan("the UAV searches for 4 while the UGV moves to 1, 1")
    assert all(t.after is None for t in out.tasks)
