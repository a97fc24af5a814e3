"""A fleet over the real protocols, two processes: ``multibot sim --serve ros2,mavlink --fleet
uav=2,ugv=2`` (a namespace per UGV, a PX4 SITL instance per UAV) and ``multibot run --robots ros2
--fleet uav=2,ugv=2``: two UGVs drive to two points while two UAVs take off."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import time

import numpy as np
import pytest

from tests.ros.conftest import ROOT, SimServer, ros_env

pytest.importorskip("rclpy")
pytest.importorskip("pymavlink")
pytestmark = pytest.mark.netns
SEED = 3
FLEET = "uav=2,ugv=2"


def _plan(world) -> dict:
    from multibot.bench.missions import _free_point

    rng = np.random.default_rng(7)
    (ax, ay), (bx, by) = _free_point(world, rng), _free_point(world, rng)
    return {"tasks": [
        {"robot": "ugv1", "task": "goPosition", "params": {"x": ax, "y": ay}},
        {"robot": "ugv2", "task": "goPosition", "params": {"x": bx, "y": by}, "after": []},
        {"robot": "uav1", "task": "takeoff", "params": {"altitude": 3.0}, "after": []},
        {"robot": "uav2", "task": "takeoff", "params": {"altitude": 5.0}, "after": []}]}


def _ground_station_heartbeats(seconds: float = 3.0) -> set[int]:
    """The system ids a ground station hears on PX4's GCS port (14550), as QGroundControl would."""
    from pymavlink import mavutil

    conn = mavutil.mavlink_connection("udpin:127.0.0.1:14550")
    seen: set[int] = set()
    deadline = time.monotonic() + seconds
    try:
        while time.monotonic() < deadline and len(seen) < 2:
            msg = conn.recv_match(type="HEARTBEAT", blocking=True, timeout=0.2)
            if msg is not None:
                seen.add(msg.get_srcSystem())
    finally:
        conn.close()
    return seen


def _topics() -> set[str]:
    import rclpy

    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("fleet_probe", context=context)
    try:
        deadline = time.monotonic() + 5.0
        while time.monotonic() < deadline:
            names = {n for n, _ in node.get_topic_names_and_types()}
            if "/uav2/camera/image_raw" in names and "/ugv2/cmd_vel" in names:
                break
            time.sleep(0.1)
        return names
    finally:
        node.destroy_node()
        rclpy.shutdown(context=context)


def test_two_ugvs_drive_and_two_uavs_take_off_over_ros2_and_mavlink():
    from multibot.sim.worldgen import generate_world

    world = generate_world(SEED, fleet={"uav": 2, "ugv": 2})
    plan = _plan(world)
    server = SimServer(seed=SEED, rtf=4.0, fleet=FLEET)
    try:
        assert _ground_station_heartbeats() == {1, 2}
        topics = _topics()
        for name in ("ugv1", "ugv2"):
            for topic in ("cmd_vel", "odom", "scan", "camera/image_raw"):
                assert f"/{name}/{topic}" in topics, (name, topic, sorted(topics))
        assert {"/uav1/camera/image_raw", "/uav2/camera/camera_info"} <= topics
        assert not any(t.startswith(("/ugv/", "/uav/")) for t in topics)
        proc = subprocess.run([sys.executable, "-m", "multibot.cli", "run", "--seed", str(SEED),
                               "--fleet", FLEET, "--robots", "ros2", "--plan-json",
                               json.dumps(plan), "--json"], cwd=ROOT, env=ros_env(),
                              capture_output=True, text=True, timeout=120)
        assert proc.stdout.strip(), proc.stderr[-3000:]
        out = json.loads(proc.stdout.strip().splitlines()[-1])
    finally:
        summary = server.stop()
    assert out["success"], [(r["robot"], r["reason"]) for r in out["results"]]
    assert [(r["robot"], r["success"]) for r in out["results"]] == [
        ("ugv1", True), ("ugv2", True), ("uav1", True), ("uav2", True)]
    assert set(out["final"]) == {"uav1", "uav2", "ugv1", "ugv2"}
    truth = summary["final"]
    for task in plan["tasks"]:
        pose = truth[task["robot"]]
        if task["task"] == "goPosition":  # each UGV where it was sent (by the simulator's truth)
            goal = task["params"]
            assert math.hypot(pose["x"] - goal["x"], pose["y"] - goal["y"]) < 0.6, task
        else:  # each UAV at its own altitude: the commands reached the vehicle they were for
            assert abs(pose["z"] - task["params"]["altitude"]) < 0.3, (task, pose)
    assert summary["collisions"] == 0
    assert summary["cmd_vel_received"] > 50
    for name in ("uav1", "uav2"):
        assert "AUTO.TAKEOFF" in [text for _, text in summary["vehicle_logs"][name]]
