"""Follow-ups that use the previous plan, through the planner's memory."""

import pytest

from multibot.core.planner import make_planner


@pytest.fixture(scope="module")
def planner():
    p = make_planner("tuned")
    yield p
    p.close()


def dialogue(planner, *commands):
    planner.reset()
    out = []
    for c in commands:
        plan = planner.plan(c)
        out.append(([str(t) for t in plan.tasks], plan.error))
    return out


def test_the_same_for_another_number(planner):
    out = dialogue(planner, "the drone searches for 3", "now the same for number 5")
    assert out[1] == (["uav.searchNum(number=5)"], None)


def test_the_car_too_drives_where_the_drone_flew(planner):
    out = dialogue(planner, "the drone flies to (2, 2)", "the car too")
    assert out[1][0] == ["ugv.goPosition(x=2.0, y=2.0)"]


def test_the_car_too_after_a_search_is_refused(planner):
    out = dialogue(planner, "search for 4", "the car too")
    assert out[1][0] == [] and "cannot" in out[1][1]


def test_go_back_is_the_last_robots(planner):
    out = dialogue(planner, "the car goes to (1, 1)", "go back")
    assert out[1][0] == ["ugv.returnToStart()"]


def test_without_memory_a_follow_up_is_not_guessed(planner):
    planner.reset()
    assert planner.plan("the car too").tasks == ()
