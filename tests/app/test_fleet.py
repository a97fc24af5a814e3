"""A fleet end to end on the built-in simulator: parallel branches, failures that stop only what
depends on them, a search split between two UAVs, two UGVs crossing, allocation, ``stop uav2``."""

import dataclasses
import json
import math
import threading

import pytest

from multibot.app.mission import run_plan
from multibot.cli import main
from multibot.domain.tasks import Plan, Task, TaskStatus
from multibot.robots.perception.detector import MODEL_PATH
from multibot.sim.world import from_dict
from multibot.sim.worldgen import generate_world

pytestmark = pytest.mark.skipif(not MODEL_PATH.is_file(),
                                reason=f"the digit model {MODEL_PATH.name} is not built yet")
FLEET = {"uav": 2, "ugv": 2}


def _without(world, number):
    return dataclasses.replace(world, landmarks=tuple(m for m in world.landmarks
                                                      if m.number != number))


def test_after_orders_the_branches_and_a_failure_stops_only_what_depends_on_it():
    world = _without(generate_world(5, size=8.0, fleet=FLEET), 9)  # a small site: quick searches
    s2 = world.start("ugv2")
    plan = Plan((Task("uav1", "searchNum", {"number": 9}),  # not in this world: fails
                 Task("ugv1", "goPosition", {"x": 0.0, "y": 0.0}, after=(0,)),
                 Task("uav2", "takeoff", {"altitude": 2.0}, after=()),
                 Task("ugv2", "goPosition", {"x": round(s2.x * 0.5, 2), "y": round(s2.y, 2)},
                      after=(2,))))
    out = run_plan(plan, world, seed=5)
    statuses = [r["status"] for r in out.results]
    assert statuses == ["failed", "skipped", "succeeded", "succeeded"], out.results
    assert "number 9 was not found" in out.reason and not out.success
    assert "task 1 (uav1.searchNum)" in out.results[1]["reason"]
    assert out.final["ugv1"] == pytest.approx({**out.final["ugv1"],
                                               "x": world.start("ugv1").x,
                                               "y": world.start("ugv1").y}, abs=0.05)
    searched, took_off, drove = (out.results[i]["seconds"] for i in (0, 2, 3))
    # the take-off and the drive ran while the search did: the whole is the longest branch
    assert took_off + drove < searched + 1.0 and out.sim_seconds < searched + took_off + drove
    assert out.collisions == 0


def test_two_uavs_looking_for_one_digit_split_the_area_and_the_first_to_find_it_ends_both():
    world = generate_world(7, fleet={"uav": 2, "ugv": 1})
    plan = Plan((Task("uav1", "searchNum", {"number": 4}),
                 Task("uav2", "searchNum", {"number": 4}, after=())))
    out = run_plan(plan, world, seed=7)
    assert out.success, out.reason
    finders = [r for r in out.results if "found_by" not in r]
    helpers = [r for r in out.results if "found_by" in r]
    assert len(finders) == 1 and len(helpers) == 1
    assert helpers[0]["found_by"] == finders[0]["robot"]
    mark = world.landmark(4)
    assert math.dist((finders[0]["x"], finders[0]["y"]), (mark.x, mark.y)) < 0.3
    assert out.collisions == 0


def test_two_ugvs_crossing_paths_never_touch():
    world = from_dict({"arena": {"size": 16},
                       "robots": {"uav": {"x": -7.0, "y": -7.0},
                                  "ugv1": {"x": -5.0, "y": 0.0},
                                  "ugv2": {"x": 5.0, "y": 0.9, "yaw": math.pi}}})
    # head on, 0.9 m apart sideways: two 0.35 m discs would touch without giving way
    plan = Plan((Task("ugv1", "goPosition", {"x": 5.0, "y": 0.0}),
                 Task("ugv2", "goPosition", {"x": -5.0, "y": 0.9}, after=())))
    closest = []

    def watch(backend, dispatcher):
        sim = backend.sim
        original = sim.step

        def step(n=1):
            original(n)
            a, b = sim.ugvs["ugv1"], sim.ugvs["ugv2"]
            closest.append(math.hypot(a.x - b.x, a.y - b.y))

        sim.step = step

    out = run_plan(plan, world, seed=1, setup=watch)
    assert out.collisions == 0, out.results
    assert min(closest) > 0.7  # two 0.35 m discs never met
    assert out.success, out.reason


def test_a_task_for_any_drone_goes_to_the_nearer_one_and_the_plan_shows_it(capsys):
    world = generate_world(2, fleet=FLEET)
    far = max(("uav1", "uav2"), key=lambda n: world.start(n).x)
    goal = {"x": round(world.start(far).x, 1), "y": 0.0}
    code = main(["run", "--seed", "2", "--fleet", "uav=2,ugv=2", "--json", "--plan-json",
                 json.dumps({"tasks": [{"robot": "uav", "task": "goToPoint", "params": goal}]})])
    out = json.loads(capsys.readouterr().out)
    assert code == 0, out["reason"]
    assert out["plan"]["tasks"][0]["robot"] == far and far in out["plan"]["assigned"][0]
    assert set(out["final"]) == {"uav1", "uav2", "ugv1", "ugv2"}


def test_a_car_then_the_car_is_one_car_end_to_end(capsys):
    code = main(["run", "a car goes to 1,1, then the car goes to the number 3", "--seed", "1",
                 "--fleet", "uav=2,ugv=2", "--backend", "tuned", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0, out["reason"]
    first, second = (t["robot"] for t in out["plan"]["tasks"])
    assert first == second in ("ugv1", "ugv2") and "the same ugv" in out["plan"]["assigned"][1]
    other = {"ugv1": "ugv2", "ugv2": "ugv1"}[first]
    start = generate_world(1, fleet=FLEET).start(other)
    assert math.dist((out["final"][other]["x"], out["final"][other]["y"]),
                     (start.x, start.y)) < 0.05  # the other car never moved


def test_stop_one_robot_ends_its_task_and_the_others_go_on():
    from multibot.robots.events import TaskStarted

    world = generate_world(3, fleet={"uav": 2, "ugv": 1})
    plan = Plan((Task("uav1", "goToPoint", {"x": 0.0, "y": 0.0, "z": 3.0}),
                 Task("uav2", "goToPoint", {"x": 0.0, "y": 5.0, "z": 4.5}, after=())))
    holder = {}

    def setup(backend, dispatcher):
        holder["d"] = dispatcher

    def on_event(event):
        if isinstance(event, TaskStarted) and event.robot == "uav2":
            threading.Thread(target=holder["d"].stop, args=("uav2",)).start()

    out = run_plan(plan, world, seed=3, setup=setup, on_event=on_event)
    by_robot = {r["robot"]: r for r in out.results}
    assert by_robot["uav1"]["status"] == TaskStatus.SUCCEEDED.value
    assert by_robot["uav2"]["status"] == TaskStatus.PREEMPTED.value
    assert "uav2 stopped" in by_robot["uav2"]["reason"]


def test_one_uav_and_one_ugv_plans_and_rule_text_are_as_before():
    from multibot.core.rules import rule_text
    from multibot.domain.competency import default_library

    lib = default_library()
    assert lib.for_fleet(["uav", "ugv"]) is lib
    assert rule_text(lib.for_fleet(["uav1", "uav2", "ugv"])) != rule_text(lib)
    assert "Fleet" not in rule_text(lib) and "after" not in rule_text(lib)
    plan = Plan((Task("uav", "searchNum", {"number": 3}), Task("ugv", "goToNum", {"number": 3})))
    out = run_plan(plan, generate_world(4), seed=4)
    assert out.success and out.plan.to_dict() == plan.to_dict()
    assert set(out.final) == {"uav", "ugv"}
    assert out.to_dict()["plan"] == {"tasks": [t.to_dict() for t in plan.tasks]}


def test_two_uavs_flying_head_on_at_one_altitude_keep_apart_and_both_arrive():
    world = from_dict({"arena": {"size": 20},
                       "robots": {"uav1": {"x": -6.0, "y": 0.0}, "uav2": {"x": 6.0, "y": 0.2},
                                  "ugv": {"x": -8.0, "y": -8.0}}})
    plan = Plan((Task("uav1", "goToPoint", {"x": 6.0, "y": 0.0, "z": 4.0}),
                 Task("uav2", "goToPoint", {"x": -6.0, "y": 0.2, "z": 4.0}, after=())))
    closest = []

    def watch(backend, dispatcher):
        sim, original = backend.sim, backend.sim.step

        def step(n=1):
            original(n)
            a, b = sim.quads["uav1"].pos, sim.quads["uav2"].pos
            if a[2] > 0.5 and b[2] > 0.5:
                closest.append(math.dist(a, b))

        sim.step = step

    out = run_plan(plan, world, seed=1, setup=watch)
    assert out.success, out.reason
    assert out.collisions == 0 and min(closest) > 1.0


def test_a_parallel_plan_runs_the_same_every_time():
    world = generate_world(1, fleet=FLEET)
    plan = Plan((Task("uav1", "searchNum", {"number": 8}),
                 Task("uav2", "searchNum", {"number": 2}, after=()),
                 Task("ugv1", "goToNum", {"number": 8}, after=(0,)),
                 Task("ugv2", "goToNum", {"number": 2}, after=(1,))))
    runs = [run_plan(plan, world, seed=1) for _ in range(3)]
    assert all(r.success and r.collisions == 0 for r in runs), [r.reason for r in runs]
    assert runs[0].final == runs[1].final == runs[2].final
    assert runs[0].results == runs[1].results == runs[2].results
