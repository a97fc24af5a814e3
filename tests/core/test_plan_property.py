"""Property: any reply whatsoever ends in a valid plan or a refusal, never an exception or a
robot command that the library does not allow."""

import json
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from multibot.core.planner import Planner
from multibot.domain.competency import default_library
from multibot.domain.tasks import Plan
from multibot.llm import make_backend

LIB = default_library()
ROBOTS = [*LIB.robots, "drone", "UGV", "boat", ""]
TASKS = sorted({t for r in LIB.robots.values() for t in r.tasks} | {"fly", "searchnum", ""})
PARAMS = sorted({p for r in LIB.robots.values() for t in r.tasks.values() for p in t.params}
                | {"speed", ""})
VALUES = st.one_of(
    st.integers(-20, 20), st.integers(), st.floats(allow_nan=True, allow_infinity=True),
    st.booleans(), st.none(), st.text(max_size=6), st.sampled_from(["3", "-2.5", "1e3", "x"]),
    st.lists(st.integers(), max_size=2))
TASK = st.fixed_dictionaries(
    {"robot": st.sampled_from(ROBOTS), "task": st.sampled_from(TASKS)},
    optional={"params": st.dictionaries(st.sampled_from(PARAMS), VALUES, max_size=4)})
REPLY = st.one_of(
    st.fixed_dictionaries({"tasks": st.lists(TASK, max_size=4)},
                          optional={"error": st.one_of(st.text(max_size=10), st.none())}),
    st.lists(TASK, max_size=3), TASK)
WRAP = st.sampled_from(["{}", "```json\n{}\n```", "Sure! Here it is: {} Done.", "{}\n\n{}",
                        "\t{}\t", "{}"[:1]])


def allowed(plan: Plan) -> bool:
    """An independent statement of what the library allows (not the validator's code)."""
    for task in plan.tasks:
        robot = LIB.robots.get(task.robot)
        spec = robot.tasks.get(task.task) if robot else None
        if spec is None or set(task.params) - set(spec.params):
            return False
        for name, p in spec.params.items():
            if name not in task.params:
                if p.required:
                    return False
                continue
            v = task.params[name]
            if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
                return False
            if p.type == "int" and not isinstance(v, int):
                return False
            if (p.min is not None and v < p.min) or (p.max is not None and v > p.max):
                return False
            if p.bounds == "arena" and abs(v) > LIB.arena.half_extent:
                return False
            if name in ("z", "altitude") and robot.limits.altitude_max is not None and (
                    v > robot.limits.altitude_max):
                return False
    return True


def check(replies: list[str]) -> Plan:
    planner = Planner(LIB, make_backend("scripted", LIB, replies=replies), repair_attempts=2)
    plan = planner.plan("a command")
    assert isinstance(plan, Plan)
    if plan.ok:
        assert plan.tasks and allowed(plan)
    else:
        assert plan.tasks == () and isinstance(plan.error, str) and plan.error
    return plan


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.text(max_size=300), min_size=3, max_size=3))
def test_any_text(replies):
    check(replies)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(REPLY, WRAP), min_size=3, max_size=3))
def test_any_plan_shaped_reply(items):
    replies = [wrap.replace("{}", json.dumps(value), 1) for value, wrap in items]
    check(replies)


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet="{}[]\",:'  tasksrobotuavnumber0123456789.-\n，。“”｛｝", max_size=200))
def test_bracket_soup(reply):
    check([reply, reply, reply])
