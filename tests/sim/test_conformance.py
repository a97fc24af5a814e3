"""The seam's conformance check: the simulator passes it; a broken backend is caught."""

import pytest

from multibot.robots.interface import CameraImage, RobotTeam
from multibot.sim.conformance import ConformanceError, check_team
from multibot.sim.drivers import SimClock, sim_team
from multibot.sim.simulator import Simulator


def test_the_simulator_conforms():
    check_team(sim_team(Simulator.from_seed(4)), active=True)


class _FrozenClock(SimClock):
    """A clock whose sleep lets no time pass: the broken backend of this test."""

    def sleep(self, duration):
        return None


def test_a_clock_that_does_not_advance_is_caught():
    sim = Simulator.from_seed(4)
    team = sim_team(sim)
    with pytest.raises(ConformanceError, match="let 0.2 s pass"):
        check_team(RobotTeam(_FrozenClock(sim), {"uav": team.uav, "ugv": team.ugv}))


def test_a_writable_camera_frame_is_caught():
    sim = Simulator.from_seed(4)
    team = sim_team(sim)
    frame = team.uav.camera()
    writable = CameraImage(frame.stamp, frame.image.copy(), frame.info, frame.pose)
    uav = type("LeakyUav", (type(team.uav),), {"camera": lambda self: writable})(sim)
    with pytest.raises(ConformanceError, match="read-only"):
        check_team(RobotTeam(team.clock, {"uav": uav, "ugv": team.ugv}))
