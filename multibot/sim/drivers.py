"""The simulator's implementation of the robot seam: a clock and the UAV and UGV drivers.

``sim_team(sim)`` is the team a backend hands the robot layer: one driver per robot the world
names (``uav``, ``ugv``, or ``uav1`` ... ``ugv2``).

Each driver call takes the simulator's lock, changes a setpoint or copies a message out, and
returns at once; only ``SimClock.sleep`` lets time pass. Refusals follow PX4: no setpoint or
takeoff while disarmed, no disarm in the air (``SafetyError`` with the reason).
"""

from __future__ import annotations

import math

from multibot.domain.errors import SafetyError
from multibot.robots.interface import (
    CameraImage,
    Clock,
    FlightMode,
    Imu,
    LaserScan,
    Odometry,
    RobotStatus,
    RobotTeam,
    Twist,
    UavDriver,
    UgvDriver,
)
from multibot.sim.config import SimEvent
from multibot.sim.simulator import Simulator


def _finite(*values: float) -> None:
    for v in values:
        if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v):
            raise SafetyError(f"setpoint {v!r} is not a finite number")


class SimClock(Clock):
    """Simulated time; ``sleep`` advances the world (or waits for its background thread)."""

    def __init__(self, sim: Simulator) -> None:
        self._sim = sim

    def now(self) -> float:
        return self._sim.time

    def sleep(self, duration: float) -> None:
        self._sim.sleep(duration)

    def enter_branch(self) -> None:
        self._sim.enter_branch()

    def leave_branch(self) -> None:
        self._sim.leave_branch()

    def wait_turn(self) -> None:
        self._sim.wait_turn()


class SimUav(UavDriver):
    """PX4-style offboard control of one simulated quadrotor (``robot``: its world name)."""

    name = "uav"

    def __init__(self, sim: Simulator, robot: str = "uav") -> None:
        self._sim = sim
        self._robot = robot
        self._quad = sim.quads[robot]

    def _event(self, kind: str) -> None:
        q = self._quad
        self._sim.events.append(SimEvent(self._sim.time, self._robot, kind, q.pos[0], q.pos[1]))

    def _require_armed(self, what: str) -> None:
        if not self._quad.armed:
            raise SafetyError(f"UAV is disarmed: arm it before {what}")

    def arm(self) -> None:
        with self._sim.lock:
            q = self._quad
            if q.armed:
                return
            if self._sim.uav_battery(self._robot) <= 0.0:
                raise SafetyError("UAV battery is empty: cannot arm")
            q.armed = True
            q.hold()
            self._event("armed")

    def disarm(self) -> None:
        with self._sim.lock:
            q = self._quad
            if not q.armed:
                return
            if not q.on_ground:
                raise SafetyError("UAV is in the air: land before disarming")
            q.armed = False
            q.mode = FlightMode.LANDED
            self._event("disarmed")

    def takeoff(self, altitude: float) -> None:
        _finite(altitude)
        with self._sim.lock:
            self._require_armed("takeoff")
            q = self._quad
            alt = min(max(float(altitude), 0.3), q.p.altitude_max)
            if q.mode in (FlightMode.LANDED, FlightMode.LANDING):
                q.mode = FlightMode.TAKING_OFF
            q.set_position(q.pos[0], q.pos[1], alt, None)

    def land(self) -> None:
        with self._sim.lock:
            q = self._quad
            if q.on_ground and q.mode is FlightMode.LANDED:
                q.armed = False
                return
            q.mode = FlightMode.LANDING
            q.set_position(q.pos[0], q.pos[1], 0.0, None)

    def set_position(self, x: float, y: float, z: float, yaw: float | None = None) -> None:
        _finite(x, y, z, *(() if yaw is None else (yaw,)))
        with self._sim.lock:
            self._require_armed("a position setpoint")
            q = self._quad
            q.set_position(float(x), float(y), float(z), None if yaw is None else float(yaw))
            if q.mode is FlightMode.LANDING:
                q.mode = FlightMode.FLYING
            elif q.mode is FlightMode.LANDED and z > 0.15:
                q.mode = FlightMode.TAKING_OFF

    def set_velocity(self, vx: float, vy: float, vz: float, yaw_rate: float = 0.0) -> None:
        _finite(vx, vy, vz, yaw_rate)
        with self._sim.lock:
            self._require_armed("a velocity setpoint")
            q = self._quad
            if q.mode is FlightMode.LANDED and vz <= 0.0:
                return  # on the ground, nothing to do
            q.set_velocity(float(vx), float(vy), float(vz), float(yaw_rate))
            if q.mode is FlightMode.LANDING:
                q.mode = FlightMode.FLYING

    def hold(self) -> None:
        with self._sim.lock:
            q = self._quad
            if q.mode is FlightMode.LANDED:
                return
            q.hold()
            if q.on_ground:  # braking on the ground: stay landed (armed, idle)
                q.mode = FlightMode.LANDED
            elif q.mode in (FlightMode.LANDING, FlightMode.TAKING_OFF):
                q.mode = FlightMode.FLYING

    def odometry(self) -> Odometry:
        with self._sim.lock:
            stamp, pose, vel = self._sim.uav_estimate(self._robot)
            yaw_rate = self._quad.rates[2]
            return Odometry(stamp, pose, Twist(vel[0], vel[1], vel[2], yaw_rate))

    def imu(self) -> Imu:
        return self._sim.uav_imu(self._robot)

    def status(self) -> RobotStatus:
        with self._sim.lock:
            q = self._quad
            return RobotStatus(self._sim.time, armed=q.armed, mode=q.mode,
                               battery=self._sim.uav_battery(self._robot),
                               collisions=self._sim.uav_contacts[self._robot],
                               extra={"altitude": q.pos[2], "thrust": q.thrust})

    def camera(self) -> CameraImage | None:
        return self._sim.camera_frame("camera", self._robot)


class SimUgv(UgvDriver):
    """Velocity control of one simulated differential-drive UGV (``robot``: its world name)."""

    name = "ugv"

    def __init__(self, sim: Simulator, robot: str = "ugv") -> None:
        self._sim = sim
        self._robot = robot
        self._ugv = sim.ugvs[robot]

    def cmd_vel(self, linear: float, angular: float) -> None:
        _finite(linear, angular)
        with self._sim.lock:
            self._ugv.command(float(linear), float(angular))

    def stop(self) -> None:
        with self._sim.lock:
            self._ugv.command(0.0, 0.0)

    def odometry(self) -> Odometry:
        with self._sim.lock:
            u = self._ugv
            return Odometry(self._sim.time, self._sim.ugv_odometry_pose(self._robot),
                            Twist(u.odo_v, 0.0, 0.0, u.odo_w))

    def scan(self) -> LaserScan | None:
        with self._sim.lock:
            stamp, ranges = self._sim.produce("lidar", self._robot)
            p = self._sim.lidar.p
            return LaserScan(stamp, self._sim.lidar.angle_min, self._sim.lidar.angle_increment,
                             p.range_min, p.range_max, ranges)

    def status(self) -> RobotStatus:
        with self._sim.lock:
            u = self._ugv
            return RobotStatus(self._sim.time, armed=True, mode=None,
                               battery=self._sim.ugv_battery(self._robot), collision=u.collision,
                               collisions=u.collisions, extra={"speed": u.v})

    def camera(self) -> CameraImage | None:
        return self._sim.camera_frame("front", self._robot)


def sim_team(sim: Simulator) -> RobotTeam:
    """The seam over ``sim``: its clock and a driver per robot, in the world's order."""
    robots: dict[str, UavDriver | UgvDriver] = {}
    for start in sim.world.robots:
        if start.name in sim.quads:
            robots[start.name] = SimUav(sim, start.name)
        elif start.name in sim.ugvs:
            robots[start.name] = SimUgv(sim, start.name)
    return RobotTeam(SimClock(sim), robots)
