"""The predictive geofence and the stop, in the real simulator: a robot driven at full speed at
each wall and at the ceiling, by hand or by the robot layer's own controllers, brakes in time
and never crosses; STOP brakes and holds the point where the UAV came to rest."""

import math

import pytest

from multibot.domain.errors import RefusalError
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.site import Site
from multibot.robots.control.limits import SafetyLimits, stopping_speed
from multibot.robots.layer import RobotLayer
from multibot.sim.drivers import sim_team
from multibot.sim.simulator import Simulator
from multibot.sim.world import RobotStart, WorldSpec
from multibot.ui.manual import ManualControl

DT = 0.05  # [s] the control period the operator's sticks and the robot layer run at
WALLS = {"east": (1, 0), "west": (-1, 0), "north": (0, 1), "south": (0, -1)}


def _sim(ugv_yaw=0.0):
    world = WorldSpec(robots=(RobotStart("uav", 0.0, 2.0), RobotStart("ugv", 0.0, 0.0, ugv_yaw)))
    return Simulator(world, seed=1)


def _fly_to_centre(sim, z=5.0):
    uav, clock = sim_team(sim).uav, sim_team(sim).clock
    uav.arm()
    uav.takeoff(z)
    clock.sleep(6.0)
    uav.set_position(0.0, 0.0, z)
    clock.sleep(6.0)


def _manual(sim, library, robots):
    manual = ManualControl(RobotLayer(sim_team(sim), library, LandmarkLibrary()))
    manual.allow(robots)
    return manual


def test_stopping_speed_is_the_braking_curve():
    assert stopping_speed(0.0, 4.0, 0.3) == 0.0
    assert stopping_speed(-1.0, 4.0, 0.3) == 0.0
    assert stopping_speed(float("nan"), 4.0, 0.3) == 0.0
    v = stopping_speed(3.0, 4.0, 0.3)
    assert v * 0.3 + v * v / 8.0 == pytest.approx(3.0)
    assert stopping_speed(3.0, 4.0, 0.0) == pytest.approx(math.sqrt(24.0))


def test_the_fence_cuts_only_motion_towards_it(library):
    limits = SafetyLimits.from_library(library, Site())
    h = limits.half_extent
    assert limits.fence_uav(0.0, 0.0, 5.0, 4.0, -4.0, 1.0) == (4.0, -4.0, 1.0)
    vx, vy, vz = limits.fence_uav(h - 0.5, 0.0, 9.6, 4.0, 0.0, 1.0)
    assert 0 < vx < 4.0 and vy == 0.0 and 0 <= vz < 1.0
    assert limits.fence_uav(h + 0.2, 0.0, 5.0, 4.0, 0.0, 0.0)[0] < 0.0  # outside: back in
    assert limits.fence_uav(0.0, 0.0, 9.99, 0.0, 0.0, 1.0)[2] < 0.0  # at the ceiling: down
    # already too fast for the distance left (the controller lags): asked for less
    lagging = limits.fence_uav(h - 2.0, 0.0, 5.0, 4.0, 0.0, 0.0, measured=(4.0, 0.0, 0.0))[0]
    assert lagging < limits.fence_uav(h - 2.0, 0.0, 5.0, 4.0, 0.0, 0.0)[0]
    assert limits.fence_uav(h + 0.2, 0.0, 5.0, -4.0, 0.0, 0.0)[0] == -4.0  # back in: free
    assert limits.fence_ugv(0.0, 0.0, 0.0, 1.5) == 1.5
    assert limits.fence_ugv(limits.ugv_fence - 0.1, 0.0, 0.0, 1.5) < 0.5
    assert limits.fence_ugv(limits.ugv_fence - 0.1, 0.0, math.pi, 1.5) == 1.5  # driving away
    assert limits.fence_ugv(limits.ugv_fence - 0.1, 0.0, math.pi, -1.5) > -0.5  # reversing in


@pytest.mark.parametrize("wall", WALLS)
def test_the_uav_driven_by_hand_at_full_speed_never_crosses_a_wall(library, wall):
    sim = _sim()
    _fly_to_centre(sim)
    manual = _manual(sim, library, {"uav"})
    limits = manual.layer.limits
    ux, uy = WALLS[wall]
    top = library.robots["uav"].limits.speed_max
    peak_speed, extreme = 0.0, 0.0
    for _ in range(int(8.0 / DT)):
        manual.command("uav", vx=ux * top * 2, vy=uy * top * 2)  # pushing past the limit
        sim_team(sim).clock.sleep(DT)
        q = sim.quad
        extreme = max(extreme, q.pos[0] * ux + q.pos[1] * uy)
        peak_speed = max(peak_speed, math.hypot(q.vel[0], q.vel[1]))
    assert peak_speed > 0.9 * top  # it did fly at full speed
    assert extreme <= limits.half_extent, f"crossed the {wall} fence: {extreme:.2f} m"
    assert extreme > limits.half_extent - 0.5  # and it got close: the fence, not a wall of fear


def test_the_uav_climbing_by_hand_never_passes_the_ceiling(library):
    sim = _sim()
    _fly_to_centre(sim, z=8.0)
    manual = _manual(sim, library, {"uav"})
    top = 0.0
    for _ in range(int(6.0 / DT)):
        manual.command("uav", vz=5.0)
        sim_team(sim).clock.sleep(DT)
        top = max(top, sim.quad.pos[2])
    assert 9.5 < top <= manual.layer.limits.altitude_max


def test_the_robot_layer_own_controller_is_fenced_too(library):
    """A goal beyond the fence (as a remote robot's adapter or a bug might send): the pilot's
    velocity set-points still stop the UAV inside, and under the ceiling."""
    sim = _sim()
    _fly_to_centre(sim, z=8.0)
    layer = RobotLayer(sim_team(sim), library, LandmarkLibrary())
    layer.uav.begin_goto(30.0, 0.0, 14.0)
    far, high = 0.0, 0.0
    for _ in range(int(10.0 / DT)):
        layer.uav.step_goto()
        sim_team(sim).clock.sleep(DT)
        far, high = max(far, sim.quad.pos[0]), max(high, sim.quad.pos[2])
    assert 9.0 < far <= layer.limits.half_extent
    assert high <= layer.limits.altitude_max


@pytest.mark.parametrize("wall", WALLS)
def test_the_ugv_driven_by_hand_at_full_speed_stops_before_a_wall(library, wall):
    ux, uy = WALLS[wall]
    sim = _sim(ugv_yaw=math.atan2(uy, ux))
    manual = _manual(sim, library, {"ugv"})
    top = library.robots["ugv"].limits.speed_max
    extreme, fastest = 0.0, 0.0
    for _ in range(int(14.0 / DT)):
        manual.command("ugv", vx=top)
        sim_team(sim).clock.sleep(DT)
        extreme = max(extreme, sim.ugv.x * ux + sim.ugv.y * uy)
        fastest = max(fastest, sim.ugv.v)
    assert fastest > 0.95 * top
    assert sim.ugv.collisions == 0
    assert manual.layer.limits.ugv_fence - 0.5 < extreme <= manual.layer.limits.ugv_fence


def test_take_off_in_the_air_does_not_bring_the_uav_down(library):
    sim = _sim()
    _fly_to_centre(sim, z=8.0)
    manual = _manual(sim, library, {"uav"})
    with pytest.raises(RefusalError, match="already in the air"):
        manual.takeoff()
    sim_team(sim).clock.sleep(3.0)
    assert sim.quad.pos[2] > 7.8


def test_the_takeoff_task_in_the_air_keeps_the_altitude(library):
    from multibot.core.dispatch import Dispatcher
    from multibot.domain.tasks import Plan, Task

    sim = _sim()
    _fly_to_centre(sim, z=8.0)
    dispatcher = Dispatcher(sim_team(sim), library, LandmarkLibrary())
    try:
        results = dispatcher.execute(Plan((Task("uav", "takeoff", {}),)))
    finally:
        dispatcher.close()
    assert results[0].success
    assert sim.quad.pos[2] > 7.8


def test_stop_brakes_the_uav_and_holds_where_it_came_to_rest(library):
    from multibot.bench.stop import uav_stop

    r = uav_stop()
    assert r["speed"] > 3.5
    assert r["stop_distance"] < 1.6 * r["min_distance"]  # braking near the tilt limit
    assert r["peak_deceleration"] > 0.9 * r["a_max"]
    assert r["flown_back"] < 0.1 and r["moved_after_rest"] < 0.2  # it holds where it stopped
    assert r["time_to_rest"] < 2 * r["min_time"]


def test_stop_brakes_the_ugv_at_its_limit(library):
    from multibot.bench.stop import ugv_stop

    r = ugv_stop()
    assert r["stop_distance"] < 1.1 * r["min_distance"] + 0.05
