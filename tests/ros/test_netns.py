"""Runs every ``netns`` test of tests/ros in a child pytest inside a private network namespace."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.ros.conftest import IN_NETNS, ROOT

pytest.importorskip("rclpy")
pytest.importorskip("pymavlink")


def _unshare_works() -> str | None:
    if shutil.which("unshare") is None or shutil.which("ip") is None:
        return "unshare or ip (iproute2) is not installed"
    probe = subprocess.run(["unshare", "-n", "true"], capture_output=True, text=True)
    return None if probe.returncode == 0 else f"unshare -n is not allowed here: {probe.stderr}"


@pytest.mark.skipif(IN_NETNS, reason="this is the run inside the namespace")
def test_ros_and_mavlink_tests_pass_in_a_private_network_namespace():
    why = _unshare_works()
    if why:
        pytest.skip(why)
    here = Path(__file__).parent
    cmd = (f"ip link set lo up && exec {sys.executable} -m pytest -q -x -p no:cacheprovider "
           f"-m netns {here}")
    env = dict(os.environ, MULTIBOT_NETNS="1", ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               ROS_LOCALHOST_ONLY="1")
    proc = subprocess.run(["unshare", "-n", "bash", "-c", cmd], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=600)
    tail = (proc.stdout + proc.stderr)[-6000:]
    print(tail)
    assert proc.returncode == 0, tail
    assert " passed" in proc.stdout


@pytest.mark.netns
def test_the_namespace_has_only_loopback():
    import socket

    assert [name for _, name in socket.if_nameindex()] == ["lo"]
