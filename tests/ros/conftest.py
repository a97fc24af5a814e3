"""ROS 2 / MAVLink tests: real protocols on loopback, inside a private network namespace.

Tests marked ``netns`` open sockets or DDS participants. In the ordinary run they are skipped and
``test_netns.py`` runs them all again in a child pytest under ``unshare -n`` (only ``lo``, up),
with ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` and ``ROS_LOCALHOST_ONLY=1``, so nothing can
reach a non-loopback address. Where ``unshare`` is impossible (no root, no user namespaces) that
one test skips and says why. The simulator runs as its own process, one per test module.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

IN_NETNS = os.environ.get("MULTIBOT_NETNS") == "1"
ROOT = Path(__file__).resolve().parents[2]


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if IN_NETNS:
        return
    skip = pytest.mark.skip(reason="runs in a private network namespace (tests/ros/test_netns.py)")
    for item in items:
        if item.get_closest_marker("netns") is not None:
            item.add_marker(skip)


def ros_env() -> dict[str, str]:
    env = dict(os.environ)
    env.update({"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_LOCALHOST_ONLY": "1",
                "PYTHONPATH": str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")})
    return env


class SimServer:
    """``multibot sim --serve ...`` as a child process; ``stop()`` returns its JSON summary."""

    def __init__(self, seed: int = 3, serve: str = "ros2,mavlink", rtf: float = 4.0,
                 camera_rate: float = 10.0, fleet: str | None = None) -> None:
        self.args = [sys.executable, "-m", "multibot.cli", "sim", "--seed", str(seed),
                     "--serve", serve, "--rtf", str(rtf), "--camera-rate", str(camera_rate),
                     "--json", *(["--fleet", fleet] if fleet else [])]
        self.rtf = rtf
        self.proc = subprocess.Popen(self.args, cwd=ROOT, env=ros_env(), stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True)
        self.stderr: list[str] = []
        self._ready = threading.Event()
        threading.Thread(target=self._read_stderr, daemon=True).start()
        if not self._ready.wait(30.0):
            self.proc.kill()
            raise RuntimeError("the simulator did not start: " + "".join(self.stderr[-20:]))

    def _read_stderr(self) -> None:
        assert self.proc.stderr is not None
        for line in self.proc.stderr:
            self.stderr.append(line)
            if "serving" in line:
                self._ready.set()

    def signal(self, signum: int) -> None:
        self.proc.send_signal(signum)

    def stop(self) -> dict:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        out, _ = self.proc.communicate(timeout=20)
        lines = [ln for ln in out.splitlines() if ln.startswith("{")]
        return json.loads(lines[-1]) if lines else {}


@pytest.fixture(scope="module")
def sim_server():
    server = SimServer()
    yield server
    server.stop()


def wait_for(predicate, timeout: float, period: float = 0.02):
    """Poll ``predicate`` until truthy (returned) or ``timeout`` [s wall] (None)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(period)
    return None
