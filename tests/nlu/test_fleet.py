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


def test_a_robot_number_said_as_a_word_is_an_index_never_an_altitude(plan):
    # what a recogniser writes for a spoken "drone 2" (the voice benchmark found "z = 2")
    assert plan("drone two flies to 3,3") == [("uav2", "goToPoint", None)]
    assert plan("car number two goes to number three") == [("ugv2", "goToNum", None)]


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


def test_while_mixed_with_then_runs_each_step_after_the_one_before(plan):
    # the paper's hand-off with a second branch: the car's second task waits for both
    assert plan("the UAV searches for 3 while the car goes to 1,1, then the car goes to the "
                "number 3") == [("uav", "searchNum", ()), ("ugv", "goPosition", ()),
                                ("ugv", "goToNum", (0, 1))]
    assert plan("drone 1 searches for 3 while car 2 goes to 1, 1. Then car 2 goes to "
                "number 3") == [("uav1", "searchNum", ()), ("ugv2", "goPosition", ()),
                                ("ugv2", "goToNum", (0, 1))]
    # a sequence first, then two branches that both wait for it
    assert plan("drone 2 takes off, then drone 1 looks for 5 at the same time as car 1 goes "
                "to 3,3") == [("uav2", "takeoff", ()), ("uav1", "searchNum", (0,)),
                              ("ugv1", "goPosition", (0,))]
    # "both" after "then": each of them waits for both searches
    assert plan("the first drone looks for 5 while the second drone looks for 6, then both "
                "cars go to number 5") == [("uav1", "searchNum", ()), ("uav2", "searchNum", ()),
                                           ("ugv1", "goToNum", (0, 1)),
                                           ("ugv2", "goToNum", (0, 1))]


def test_while_beside_a_subordinate_clause_stays_one_sequence(plan):
    steps = plan("once drone 1 has found 3, car 1 goes to it while drone 2 takes off")
    assert all(after is None for _, _, after in steps)


def test_the_steps_of_a_mixed_command_are_the_whole_commands_tasks():
    from multibot.domain.tasks import Task
    from multibot.nlu.fleet import fleet_plan

    library = default_library().for_fleet(fleet_names(parse_fleet("uav=2,ugv=2")))
    tokens = "drone 1 looks for 3 while car 1 goes to 1 , 1 then car 1 goes home".split()
    whole = [Task("uav1", "searchNum", {"number": 3}), Task("ugv1", "goPosition",
                                                            {"x": 1.0, "y": 1.0}),
             Task("ugv1", "returnToStart", {})]

    def steps(step, done):  # reads the first step's point otherwise than the whole command
        return whole[:2] if not done else [Task("ugv1", "goPosition", {"x": 2.0, "y": 2.0})]

    assert fleet_plan(whole, tokens, library, steps) == whole  # one sequence, as written


def test_the_other_robot_is_a_different_one(plan):
    assert plan("a drone searches for 3, then the other drone searches for 5") == [
        ("uav1", "searchNum", None), ("uav2", "searchNum", None)]
    assert plan("drone two takes off, then the other drone searches for 4") == [
        ("uav2", "takeoff", None), ("uav1", "searchNum", None)]
    assert plan("another drone looks for 6") == [("uav", "searchNum", None)]  # any drone


def test_an_ordinal_before_a_two_word_name_names_that_robot(plan):
    assert plan("the first aerial vehicle takes off") == [("uav1", "takeoff", None)]


def test_the_other_robot_of_a_type_with_one_robot_is_refused():
    from multibot.core.planner import make_planner

    planner = make_planner("tuned", default_library().for_fleet(
        fleet_names(parse_fleet("uav=1,ugv=2"))), memory_turns=0)
    out = planner.plan("the drone takes off, then the other drone searches for 4")
    assert not out.tasks and "no other uav" in (out.error or "")
