"""A small kinematic test double behind the robot seam, for the robot layer's unit tests.

Axis-aligned boxes, a unicycle UGV whose odometry drifts, a LiDAR ray-cast against the boxes and
walls, a first-order UAV, and a detector double that "sees" landmarks inside the nadir camera's
footprint. The feature itself runs on the real simulator (multibot.sim); this double only keeps
unit tests small, fast and independent of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from multibot.robots.interface import (
    CameraImage,
    CameraInfo,
    Clock,
    FlightMode,
    Imu,
    LaserScan,
    Odometry,
    Pose,
    RobotStatus,
    RobotTeam,
    Twist,
    UavDriver,
    UgvDriver,
)

DOWN = (0, -1, 0, -1, 0, 0, 0, 0, -1)  # camera x = body -y, camera y = body -x, z = down


@dataclass
class FakeWorld:
    half: float = 10.0  # [m]
    boxes: list[tuple[float, float, float, float]] = field(default_factory=list)  # x0,y0,x1,y1
    landmarks: dict[int, tuple[float, float]] = field(default_factory=dict)

    def clearance(self, x: float, y: float) -> float:
        """Distance [m] from a point to the nearest box or wall."""
        d = self.half - max(abs(x), abs(y))
        for x0, y0, x1, y1 in self.boxes:
            dx = max(x0 - x, 0.0, x - x1)
            dy = max(y0 - y, 0.0, y - y1)
            d = min(d, math.hypot(dx, dy) if (dx or dy) else -1.0)
        return d

    def raycast(self, x: float, y: float, angles: np.ndarray, rmax: float) -> np.ndarray:
        c, s = np.cos(angles), np.sin(angles)
        with np.errstate(divide="ignore", invalid="ignore"):
            tx = np.where(c > 0, (self.half - x) / c, np.where(c < 0, (-self.half - x) / c, np.inf))
            ty = np.where(s > 0, (self.half - y) / s, np.where(s < 0, (-self.half - y) / s, np.inf))
            r = np.minimum(tx, ty)
            for x0, y0, x1, y1 in self.boxes:
                t1, t2 = (x0 - x) / c, (x1 - x) / c
                t3, t4 = (y0 - y) / s, (y1 - y) / s
                tmin = np.maximum(np.minimum(t1, t2), np.minimum(t3, t4))
                tmax = np.minimum(np.maximum(t1, t2), np.maximum(t3, t4))
                hit = (tmax >= tmin) & (tmin > 0)
                r = np.where(hit & (tmin < r), tmin, r)
        return np.where(r < rmax, r, np.inf).astype(np.float32)


class FakeClock(Clock):
    def __init__(self, team: FakeTeam) -> None:
        self.t = 0.0
        self.team = team

    def now(self) -> float:
        return self.t

    def sleep(self, duration: float) -> None:
        n = max(1, int(round(duration / 0.01)))
        for _ in range(n):
            self.t += duration / n
            self.team.step(duration / n)


class FakeUgv(UgvDriver):
    radius = 0.3  # [m]

    def __init__(self, world: FakeWorld, x: float, y: float, yaw: float,
                 drift: tuple[float, float] = (1.03, 0.02)) -> None:
        self.world = world
        self.x, self.y, self.yaw = x, y, yaw
        self.ox, self.oy, self.oyaw = x, y, yaw
        self.v = self.w = 0.0
        self.drift = drift  # odometry scale on distance, yaw bias [rad/m]
        self.collisions = 0
        self.touching = False
        self.t = 0.0
        self._scan: LaserScan | None = None
        self._next_scan = 0.0
        self.max_speed_seen = 0.0

    def cmd_vel(self, linear: float, angular: float) -> None:
        self.v, self.w = linear, angular
        self.max_speed_seen = max(self.max_speed_seen, abs(linear))

    def stop(self) -> None:
        self.v = self.w = 0.0

    def step(self, dt: float) -> None:
        self.t += dt
        nyaw = self.yaw + self.w * dt
        nx = self.x + self.v * math.cos(nyaw) * dt
        ny = self.y + self.v * math.sin(nyaw) * dt
        touching = self.world.clearance(nx, ny) < self.radius
        if touching and not self.touching:
            self.collisions += 1
        self.touching = touching
        if not touching:
            self.x, self.y = nx, ny
        self.yaw = nyaw
        ds = abs(self.v) * dt if not touching else 0.0
        scale, bias = self.drift
        self.oyaw += self.w * dt + bias * ds
        self.ox += math.copysign(ds, self.v) * scale * math.cos(self.oyaw)
        self.oy += math.copysign(ds, self.v) * scale * math.sin(self.oyaw)
        if self.t >= self._next_scan:
            self._next_scan = self.t + 0.1
            ang = -math.pi + np.arange(360) * (2 * math.pi / 360)
            r = self.world.raycast(self.x, self.y, ang + self.yaw, 12.0)
            self._scan = LaserScan(self.t, -math.pi, 2 * math.pi / 360, 0.1, 12.0, r)

    def odometry(self) -> Odometry:
        return Odometry(self.t, Pose(self.ox, self.oy, 0.0, yaw=self.oyaw),
                        Twist(self.v, 0.0, 0.0, self.w))

    def scan(self) -> LaserScan | None:
        return self._scan

    def status(self) -> RobotStatus:
        return RobotStatus(self.t, collision=self.touching, collisions=self.collisions)

    def camera(self) -> CameraImage | None:
        return None


class FakeUav(UavDriver):
    info = CameraInfo(640, 480, 320.0, 320.0, 319.5, 239.5, DOWN)

    def __init__(self, x: float, y: float) -> None:
        self.pos = [x, y, 0.0]
        self.vel = [0.0, 0.0, 0.0]
        self.yaw = 0.0
        self.mode = FlightMode.LANDED
        self.sp: tuple[str, tuple[float, ...]] = ("hold", (x, y, 0.0))
        self.t = 0.0
        self.frames: dict[int, Pose] = {}
        self.max_speed_seen = 0.0

    def arm(self) -> None: ...

    def disarm(self) -> None: ...

    def takeoff(self, altitude: float) -> None:
        self.mode = FlightMode.TAKING_OFF
        self.sp = ("pos", (self.pos[0], self.pos[1], altitude))

    def land(self) -> None:
        self.mode = FlightMode.LANDING
        self.sp = ("pos", (self.pos[0], self.pos[1], 0.0))

    def set_position(self, x: float, y: float, z: float, yaw: float | None = None) -> None:
        self.sp = ("pos", (x, y, z))
        if yaw is not None:
            self.yaw = yaw

    def set_velocity(self, vx: float, vy: float, vz: float, yaw_rate: float = 0.0) -> None:
        self.sp = ("vel", (vx, vy, vz))

    def hold(self) -> None:
        self.sp = ("pos", tuple(self.pos))

    def step(self, dt: float) -> None:
        self.t += dt
        if self.mode == FlightMode.LANDED:
            return
        kind, v = self.sp
        if kind == "pos":
            want = [max(-4.0, min(4.0, 1.5 * (v[i] - self.pos[i]))) for i in range(3)]
        else:
            want = list(v)
        for i in range(3):
            self.vel[i] += (want[i] - self.vel[i]) * min(1.0, dt / 0.2)
            self.pos[i] += self.vel[i] * dt
        self.max_speed_seen = max(self.max_speed_seen, math.hypot(self.vel[0], self.vel[1]))
        if self.mode == FlightMode.TAKING_OFF and abs(self.pos[2] - v[2]) < 0.05:
            self.mode = FlightMode.FLYING
        if self.mode == FlightMode.LANDING and self.pos[2] < 0.02:
            self.pos[2], self.mode, self.vel = 0.0, FlightMode.LANDED, [0.0, 0.0, 0.0]

    def odometry(self) -> Odometry:
        return Odometry(self.t, Pose(*self.pos, yaw=self.yaw), Twist(*self.vel))

    def imu(self) -> Imu:
        return Imu(self.t, (0.0, 0.0, 0.0), (0.0, 0.0, 9.81))

    def status(self) -> RobotStatus:
        return RobotStatus(self.t, mode=self.mode)

    def camera(self) -> CameraImage | None:
        grey = np.zeros((2, 2), np.uint8)
        pose = Pose(*self.pos, yaw=self.yaw)
        self.frames[id(grey)] = pose  # the detection worker hands the detector frame.grey
        return CameraImage.from_grey(self.t, grey, self.info, pose)


@dataclass(frozen=True)
class FakeDetection:
    number: int
    confidence: float
    u: float
    v: float
    size_px: float


class FakeDetector:
    """Sees the world's landmarks that fall inside the nadir camera's image."""

    def __init__(self, world: FakeWorld, uav: FakeUav) -> None:
        self.world, self.uav = world, uav
        self.calls = 0

    def detect(self, image: np.ndarray) -> list[FakeDetection]:
        self.calls += 1
        pose = self.uav.frames.pop(id(image))
        info = self.uav.info
        out = []
        if pose.z < 0.5:
            return out
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        for n, (x, y) in self.world.landmarks.items():
            bx = c * (x - pose.x) + s * (y - pose.y)
            by = -s * (x - pose.x) + c * (y - pose.y)
            u = info.cx + info.fx * -by / pose.z
            v = info.cy + info.fy * -bx / pose.z
            size = info.fx * 0.8 / pose.z
            if size / 2 < u < info.width - size / 2 and size / 2 < v < info.height - size / 2:
                out.append(FakeDetection(n, 0.95, u, v, size))
        return out


def fake_pixel_to_floor(u: float, v: float, info: CameraInfo, pose: Pose) -> tuple[float, float]:
    """Inverse of the detector double's projection (level nadir camera)."""
    bx = -(v - info.cy) * pose.z / info.fy
    by = -(u - info.cx) * pose.z / info.fx
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return pose.x + c * bx - s * by, pose.y + s * bx + c * by


class FakeTeam:
    def __init__(self, world: FakeWorld, ugv_start: tuple[float, float, float] = (-8, -8, 0.0),
                 uav_start: tuple[float, float] = (-8, -6.8)) -> None:
        self.world = world
        self.ugv = FakeUgv(world, *ugv_start)
        self.uav = FakeUav(*uav_start)
        self.clock = FakeClock(self)
        self.ugv.step(0.0)

    def step(self, dt: float) -> None:
        self.ugv.step(dt)
        self.uav.step(dt)

    def team(self) -> RobotTeam:
        return RobotTeam(self.clock, {"uav": self.uav, "ugv": self.ugv})

    def detector(self) -> FakeDetector:
        return FakeDetector(self.world, self.uav)
