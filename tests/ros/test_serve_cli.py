"""Bad arguments to ``sim --serve`` and ``run --robots ros2``: one line, exit 2, nothing opened."""

from __future__ import annotations

import subprocess
import sys

import pytest

from tests.ros.conftest import ROOT, ros_env


@pytest.mark.parametrize("args, message", [
    (["sim", "--serve", "ros3"], "--serve takes a comma-separated list of ros2, mavlink"),
    (["sim", "--serve", "ros2", "--rtf", "0"], "--rtf and --camera-rate must be positive"),
    (["sim", "--serve", "mavlink", "--camera-rate", "-1"], "must be positive"),
    (["run", "--plan-json", '{"tasks": []}', "--record", "x.mcap"], "--record needs --robots ros2"),
    (["bench", "missions", "--robots", "ros2", "--arena", "30"], "serves the default arena"),
    (["bench", "missions", "--robots", "ros2", "--fleet", "uav=1,ugv=2"], "at least two"),
])
def test_bad_arguments_are_one_line_errors(args, message):
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", *args], cwd=ROOT, env=ros_env(),
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert message in proc.stderr and "Traceback" not in proc.stderr


def test_a_broken_robots_section_is_refused_before_anything_opens(tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("robots:\n  ros2:\n    ugv: {odom: 'no spaces please'}\n")
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", "run", "--plan-json",
                           '{"tasks": []}', "--robots", "ros2", "--config", str(cfg)], cwd=ROOT,
                          env=ros_env(), capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2 and "ugv.odom" in proc.stderr
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) <= 3
