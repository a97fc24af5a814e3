"""The ros2 backend's settings: defaults are the contract; a user's file points them elsewhere."""

from __future__ import annotations

import pytest

from multibot.domain.errors import ConfigError
from multibot.ros.config import Ros2Settings


def test_defaults_are_the_contracts_topics_and_px4_sitl_port():
    s = Ros2Settings()
    ugv = s.ugv
    assert [ugv.topic(t) for t in (ugv.cmd_vel, ugv.odom, ugv.scan)] == [
        "/ugv/cmd_vel", "/ugv/odom", "/ugv/scan"]
    assert ugv.topic(ugv.camera.image) == "/ugv/camera/image_raw"
    assert s.uav.camera.image == "/uav/camera/image_raw"
    assert s.uav.mavlink_url == "udpin:127.0.0.1:14540"
    assert s.clock_topic == "/clock" and s.use_sim_time and s.watchdog < 1.0


def test_a_users_file_renames_topics_and_rejects_unknown_keys(tmp_path):
    good = tmp_path / "robots.yaml"
    good.write_text("robots:\n  ros2:\n    use_sim_time: false\n"
                    "    ugv: {namespace: /tb4, scan_qos: reliable, camera: null}\n"
                    "    uav: {mavlink_url: 'udpin:127.0.0.1:14541', local_origin: [2, -3]}\n")
    s = Ros2Settings.load(good)
    assert s.ugv.topic(s.ugv.odom) == "/tb4/odom" and s.ugv.camera is None
    assert s.uav.local_origin == (2.0, -3.0) and not s.use_sim_time
    bad = tmp_path / "bad.yaml"
    bad.write_text("robots:\n  ros2:\n    ugv: {namespase: /tb4}\n")
    with pytest.raises(ConfigError, match="namespase"):
        Ros2Settings.load(bad)
    for text, field in (("watchdog: -1", "watchdog"), ("ugv: {odom: 'od om'}", "odom"),
                        ("ugv: {namespace: ugv}", "namespace"), ("node_name: 9x", "node_name"),
                        ("uav: {mavlink_url: 'http://x'}", "mavlink_url")):
        bad.write_text(f"robots:\n  ros2:\n    {text}\n")
        with pytest.raises(ConfigError, match=field):
            Ros2Settings.load(bad)


def test_the_robot_side_modules_do_not_import_the_simulator():
    """The adapter's robot side stays behind the seam (STYLE.md §6): no multibot.sim."""
    import ast
    from pathlib import Path

    root = Path(__file__).resolve().parents[2] / "multibot" / "ros"
    for name in ("config", "conversions", "node", "px4", "ugv", "uav", "backend", "record"):
        tree = ast.parse((root / f"{name}.py").read_text())
        imported = {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)} | {
            a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
        assert not any(m and m.startswith("multibot.sim") for m in imported), name


def test_a_fleet_derives_each_robots_topics_and_px4_instance_from_its_name(tmp_path):
    s = Ros2Settings()
    assert s.robot("ugv") == s.ugv and s.robot("uav") == s.uav  # one of each: as before
    ugv2 = s.robot("ugv2")
    assert ugv2.topic(ugv2.cmd_vel) == "/ugv2/cmd_vel"
    assert ugv2.topic(ugv2.camera.image) == "/ugv2/camera/image_raw"
    uav1, uav2 = s.robot("uav1"), s.robot("uav2")
    assert (uav1.mavlink_url, uav1.system_id) == ("udpin:127.0.0.1:14540", 1)
    assert (uav2.mavlink_url, uav2.system_id) == ("udpin:127.0.0.1:14541", 2)
    assert uav2.camera.image == "/uav2/camera/image_raw"
    assert list(s.fleet(["uav1", "uav2", "ugv1"])) == ["uav1", "uav2", "ugv1"]
    cfg = tmp_path / "fleet.yaml"
    cfg.write_text("robots:\n  ros2:\n    robots:\n"
                   "      ugv2: {namespace: /tb4_2}\n"
                   "      uav2: {mavlink_url: 'udpin:127.0.0.1:14600', system_id: 7}\n")
    s = Ros2Settings.load(cfg)
    assert s.robot("ugv2").topic("odom") == "/tb4_2/odom" and s.robot("ugv1").namespace == "/ugv1"
    assert (s.robot("uav2").mavlink_url, s.robot("uav2").system_id) == (
        "udpin:127.0.0.1:14600", 7)
    for text, field in (("ugv2: {namespase: /x}", "ugv2"), ("car3: {}", "car3"),
                        ("uav1: {system_id: 0}", "system_id")):
        cfg.write_text(f"robots:\n  ros2:\n    robots:\n      {text}\n")
        with pytest.raises(ConfigError, match=field):
            Ros2Settings.load(cfg)
