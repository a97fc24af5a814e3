"""Manual control goes through the robot layer's safety limits (the missions' own)."""

import math

import pytest

from multibot.domain.errors import RefusalError
from multibot.domain.landmarks import LandmarkLibrary
from multibot.robots.interface import FlightMode
from multibot.robots.layer import RobotLayer
from multibot.ui.manual import ManualControl
from tests.robots.fakes import FakeTeam, FakeWorld


@pytest.fixture
def manual(library):
    fake = FakeTeam(FakeWorld(), ugv_start=(0.0, 0.0, 0.0), uav_start=(0.0, 0.0))
    layer = RobotLayer(fake.team(), library, LandmarkLibrary())
    control = ManualControl(layer)
    control.allow({"uav", "ugv"})
    return control, fake, layer


def test_ugv_commands_are_held_to_the_layers_limits(manual):
    control, fake, layer = manual
    cmd = control.command("ugv", vx=50.0, wz=-50.0)
    assert (cmd.vx, cmd.wz) == (layer.limits.ugv_speed_max, -layer.limits.ugv_yaw_rate_max)
    assert (fake.ugv.v, fake.ugv.w) == (cmd.vx, cmd.wz)


def test_uav_speed_is_capped_keeping_the_direction_and_the_fence_cuts_outward_motion(manual):
    control, fake, layer = manual
    fake.uav.mode = FlightMode.FLYING
    fake.uav.pos = [0.0, 0.0, 3.0]
    cmd = control.command("uav", vx=30.0, vy=30.0)
    assert math.hypot(cmd.vx, cmd.vy) == pytest.approx(layer.limits.uav_speed_max)
    assert cmd.vx == pytest.approx(cmd.vy)
    fake.uav.pos = [layer.limits.half_extent - 0.05, 0.0, layer.limits.altitude_max]
    cmd = control.command("uav", vx=1.0, vy=1.0, vz=1.0)
    # at the fence and the ceiling the predictive fence sends it back in, not further
    assert cmd.vx <= 0.0 and cmd.vz <= 0.0 and cmd.vy == 1.0
    assert fake.uav.sp == ("vel", (cmd.vx, 1.0, cmd.vz))
    fake.uav.pos = [layer.limits.half_extent - 2.0, 0.0, 5.0]
    cmd = control.command("uav", vx=4.0)
    assert 0.0 < cmd.vx < 4.0  # 2 m short of the fence: no faster than it can stop


def test_a_non_number_is_refused_and_nothing_moves(manual):
    control, fake, _ = manual
    with pytest.raises(RefusalError, match="not a finite number"):
        control.command("ugv", vx=float("nan"))
    assert (fake.ugv.v, fake.ugv.w) == (0.0, 0.0)


def test_takeoff_above_the_ceiling_is_refused(manual):
    control, fake, _ = manual
    with pytest.raises(RefusalError, match="ceiling"):
        control.takeoff(25.0)
    assert fake.uav.mode is FlightMode.LANDED
