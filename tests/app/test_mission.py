"""``multibot run`` end to end on the built-in simulator, fixed seeds, all six tasks."""

import json
import math

import pytest

from multibot.cli import main
from multibot.robots.perception.detector import MODEL_PATH
from multibot.sim.worldgen import generate_world

needs_model = pytest.mark.skipif(not MODEL_PATH.is_file(),
                                 reason=f"the digit model {MODEL_PATH.name} is not built yet")


def run_json(capsys, tasks, seed):
    code = main(["run", "--plan-json", json.dumps({"tasks": tasks}), "--seed", str(seed),
                 "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == (0 if out["success"] else 1)
    return out


def test_go_position(capsys):
    out = run_json(capsys, [{"robot": "ugv", "task": "goPosition", "params": {"x": -2, "y": 3}}],
                   seed=1)
    assert out["success"], out["reason"]
    assert set(out) >= {"success", "plan", "results", "sim_seconds", "final"}
    [r] = out["results"]
    assert (r["task"], r["success"], r["reason"]) == ("goPosition", True, "")
    assert math.dist((out["final"]["ugv"]["x"], out["final"]["ugv"]["y"]), (-2, 3)) < 0.35
    assert out["collisions"] == 0 and out["sim_seconds"] > 1.0


def test_takeoff_and_go_to_point(capsys):
    out = run_json(capsys, [{"robot": "uav", "task": "takeoff", "params": {"altitude": 4}},
                            {"robot": "uav", "task": "goToPoint",
                             "params": {"x": 2, "y": -3, "z": 5}}], seed=2)
    assert out["success"], out["reason"]
    uav = out["final"]["uav"]
    assert math.dist((uav["x"], uav["y"], uav["z"]), (2, -3, 5)) < 0.35
    assert set(uav) == {"x", "y", "z", "yaw"}


def test_go_to_uav_loc(capsys):
    out = run_json(capsys, [{"robot": "uav", "task": "goToPoint", "params": {"x": 0, "y": 0}},
                            {"robot": "ugv", "task": "goToUavLoc", "params": {}}], seed=3)
    assert out["success"], out["reason"]
    f = out["final"]
    assert math.dist((f["ugv"]["x"], f["ugv"]["y"]), (f["uav"]["x"], f["uav"]["y"])) < 0.4


@needs_model
@pytest.mark.parametrize("seed", [4, 5])
def test_search_then_go_to_num(capsys, seed):
    world = generate_world(seed)
    mark = world.landmarks[seed % 9]
    out = run_json(capsys, [{"robot": "uav", "task": "searchNum",
                             "params": {"number": mark.number}},
                            {"robot": "ugv", "task": "goToNum",
                             "params": {"number": mark.number}}], seed=seed)
    assert out["success"], out["reason"]
    found = out["results"][0]
    assert math.dist((found["x"], found["y"]), (mark.x, mark.y)) < 0.3
    f = out["final"]
    assert math.dist((f["ugv"]["x"], f["ugv"]["y"]), (mark.x, mark.y)) < 0.5
    assert out["collisions"] == 0


def test_a_refused_plan_moves_nothing(capsys):
    world = generate_world(6)
    out = run_json(capsys, [{"robot": "ugv", "task": "goPosition", "params": {"x": 1, "y": 1}},
                            {"robot": "uav", "task": "goToPoint",
                             "params": {"x": 1, "y": 1, "z": 25}}], seed=6)
    assert not out["success"] and "ceiling" in out["reason"]
    start = world.start("ugv")
    assert (out["final"]["ugv"]["x"], out["final"]["ugv"]["y"]) == (start.x, start.y)
    assert [(r["task"], r["success"], r["status"]) for r in out["results"]] == [
        ("goPosition", False, "refused"), ("goToPoint", False, "refused")]
    assert all(r["reason"] == out["reason"] for r in out["results"])
    assert out["reason"].startswith("task 2 (uav.goToPoint")
    assert out["sim_seconds"] == 0.0


def test_readable_log_has_the_operator_messages(capsys):
    code = main(["run", "--plan-json",
                 '{"tasks":[{"robot":"uav","task":"takeoff","params":{}}]}', "--seed", "7"])
    text = capsys.readouterr().out
    assert code == 0
    assert "MultiBotGPT: Obtained the task, executing." in text
    assert "success" in text


@needs_model
def test_go_to_num_of_an_unknown_digit_searches_first(capsys):
    world = generate_world(8)
    mark = world.landmarks[2]
    out = run_json(capsys, [{"robot": "ugv", "task": "goToNum",
                             "params": {"number": mark.number}}], seed=8)
    assert out["success"], out["reason"]
    [r] = out["results"]
    assert r["searched"] is True
    assert str(mark.number) in out["landmarks"]
    f = out["final"]["ugv"]
    assert math.dist((f["x"], f["y"]), (mark.x, mark.y)) < 0.5
