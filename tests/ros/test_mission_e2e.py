"""End to end, two processes: ``multibot sim --serve ros2,mavlink`` and ``multibot run ...
--robots ros2 --json``: the paper's mission from plain language, then all six tasks."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from tests.ros.conftest import ROOT, SimServer, ros_env

pytest.importorskip("rclpy")
pytest.importorskip("pymavlink")
pytestmark = pytest.mark.netns
SEED = 3


def _run(*args: str, timeout: float = 120) -> dict:
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", "run", *args, "--robots", "ros2",
                           "--json"], cwd=ROOT, env=ros_env(), capture_output=True, text=True,
                          timeout=timeout)
    assert proc.stdout.strip(), proc.stderr[-3000:]
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_language_mission_then_the_six_tasks_over_ros2_and_mavlink(tmp_path):
    from multibot.bench.missions import _free_point
    from multibot.sim.worldgen import generate_world

    world = generate_world(SEED)
    server = SimServer(seed=SEED, rtf=4.0)
    try:
        out = _run("The UAV searches for number 6, then the UGV goes to number 6.",
                   "--record", str(tmp_path / "mission.mcap"))
        assert out["success"], out["reason"]
        assert [r["task"] for r in out["results"]] == ["searchNum", "goToNum"]
        six = world.landmark(6)
        found = out["results"][0]
        assert math.hypot(found["x"] - six.x, found["y"] - six.y) < 0.3
        ugv = out["final"]["ugv"]
        assert math.hypot(ugv["x"] - six.x, ugv["y"] - six.y) < 0.6

        gx, gy = _free_point(world, np.random.default_rng(7))
        three = world.landmark(3)
        plan = {"tasks": [
            {"robot": "uav", "task": "takeoff", "params": {"altitude": 4.0}},
            {"robot": "uav", "task": "goToPoint", "params": {"x": 2.0, "y": 1.0, "z": 4.0}},
            {"robot": "uav", "task": "searchNum", "params": {"number": 3}},
            {"robot": "ugv", "task": "goPosition", "params": {"x": gx, "y": gy}},
            {"robot": "ugv", "task": "goToUavLoc", "params": {}},
            {"robot": "ugv", "task": "goToNum", "params": {"number": 3}}]}
        out = _run("--plan-json", json.dumps(plan), timeout=180)
        assert out["success"], [(r["task"], r["reason"]) for r in out["results"]]
        assert [r["success"] for r in out["results"]] == [True] * 6
        found = out["results"][2]
        assert math.hypot(found["x"] - three.x, found["y"] - three.y) < 0.3
    finally:
        summary = server.stop()
    assert summary["collisions"] == 0
    truth = summary["final"]["ugv"]
    assert math.hypot(truth["x"] - three.x, truth["y"] - three.y) < 0.6
    assert summary["cmd_vel_received"] > 50
    _check_bag(tmp_path / "mission")


def _check_bag(path):
    """The bag opens with rosbags' reader and holds every topic and the mission events."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    assert (path / "metadata.yaml").is_file() and (path / "mission.mcap").is_file()
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS2_JAZZY)) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        for topic in ("/clock", "/ugv/odom", "/ugv/scan", "/ugv/cmd_vel", "/ugv/bumper",
                      "/uav/pose", "/uav/camera/camera_info", "/multibot/events"):
            assert counts.get(topic, 0) > 0, (topic, counts)
        events = [json.loads(reader.deserialize(raw, c.msgtype).data)
                  for c, _, raw in reader.messages([c for c in reader.connections
                                                    if c.topic == "/multibot/events"])]
        odom = next(reader.deserialize(raw, c.msgtype) for c, _, raw in reader.messages(
            [c for c in reader.connections if c.topic == "/ugv/odom"]))
    assert odom.header.frame_id == "ugv/odom"
    kinds = [e["kind"] for e in events]
    assert kinds[0] == "plan" and kinds[-1] == "done" and events[-1]["data"]["success"]


def test_a_run_without_robots_fails_with_a_reason_and_does_not_hang():
    plan = '{"tasks":[{"robot":"ugv","task":"goPosition","params":{"x":1,"y":1}}]}'
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", "run", "--plan-json", plan,
                           "--robots", "ros2", "--json", "--config",
                           str(ROOT / "tests/ros/quick.yaml")], cwd=ROOT, env=ros_env(),
                          capture_output=True, text=True, timeout=60)
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert proc.returncode == 1 and not out["success"]
    assert out["reason"].startswith("robots not found")
    assert "/clock" in out["reason"] and "UGV" in out["reason"] and "UAV" in out["reason"]


def test_the_simulator_killed_mid_mission_ends_the_run_at_once_with_the_reason():
    import time

    from multibot.sim.worldgen import generate_world

    start = generate_world(SEED).start("ugv")
    plan = json.dumps({"tasks": [{"robot": "ugv", "task": "goPosition",
                                  "params": {"x": -start.x * 0.6, "y": -start.y * 0.6}}]})
    server = SimServer(seed=SEED, rtf=2.0)
    try:
        run = subprocess.Popen([sys.executable, "-m", "multibot.cli", "run", "--plan-json", plan,
                                "--robots", "ros2", "--json"], cwd=ROOT, env=ros_env(),
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(5.0)
        assert run.poll() is None, "the run ended before the fault"
        server.proc.kill()  # SIGKILL: no goodbye from either robot or the clock
        t_kill = time.monotonic()
        stdout, stderr = run.communicate(timeout=20)
        ended = time.monotonic() - t_kill
    finally:
        server.stop()
    out = json.loads(stdout.strip().splitlines()[-1])
    assert not out["success"] and run.returncode == 1
    assert "clock stopped" in out["reason"] or "lost" in out["reason"], out["reason"]
    assert ended < 5.0, f"the run took {ended:.1f} s to give up"


def test_the_console_drives_the_served_robots_through_the_registry():
    """``multibot console --robots ros2``: the operator's line, carried out over ROS 2 + MAVLink
    (the console opens robots through multibot/app/robots.py like every front)."""
    server = SimServer(seed=SEED, rtf=4.0)
    try:
        lines = "The UAV searches for number 6, then the UGV goes to number 6.\n"
        proc = subprocess.run([sys.executable, "-m", "multibot.cli", "console", "--robots", "ros2",
                               "--no-web", "--seed", str(SEED)], input=lines, cwd=ROOT,
                              env=ros_env(), capture_output=True, text=True, timeout=120)
    finally:
        server.stop()
    assert "Mission complete" in proc.stdout, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "Saw number 6" in proc.stdout


def test_the_console_says_in_one_line_when_no_robots_answer():
    env = dict(ros_env(), MULTIBOT_CONFIG=str(ROOT / "tests/ros/quick.yaml"))
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", "console", "--robots", "ros2",
                           "--no-web"], input="", cwd=ROOT, env=env, capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode != 0 and "Traceback" not in proc.stderr
    assert "not connected" in proc.stderr
