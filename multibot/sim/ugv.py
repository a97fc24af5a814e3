"""A 4-wheel differential-drive (skid-steer) UGV: velocity commands with acceleration limits,
collision with boxes and walls, and drifting wheel odometry.

Kinematics: the unicycle model (Siegwart & Nourbakhsh, *Introduction to Autonomous Mobile
Robots*, §3.2) integrated exactly over a step (arc motion). Commands ``(v, w)`` are clamped to the
speed limits; the actual velocities follow them under acceleration limits. The footprint is a
disc of ``radius``; a step that would make it touch a box or a wall is undone: the UGV stops,
its command is cleared, and a collision is counted (on the first step of each contact).

Wheel odometry integrates the wheels' measured velocities, with per-run scale errors (tyre
radius, and skid on turning, larger) and per-step noise proportional to the distance rolled, so
it drifts with distance as a real skid-steer's odometry does.

Other UGVs (``others``, set by the simulator) are discs of their own radius: touching one is a
collision like touching a box.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from multibot.domain.angles import wrap_angle
from multibot.sim.world import WorldSpec


@dataclass
class UgvParams:
    radius: float = 0.35  # [m] footprint disc
    speed_max: float = 1.5  # [m/s]
    turn_max: float = 2.0  # [rad/s]
    accel_max: float = 1.0  # [m/s^2]
    alpha_max: float = 3.0  # [rad/s^2]
    odo_scale_std: float = 0.01  # per-run linear scale error (1 sigma)
    odo_turn_scale_std: float = 0.03  # per-run angular scale error (skid)
    odo_noise: float = 0.01  # [m / sqrt(m)] random walk of position per metre rolled
    odo_yaw_noise: float = 0.01  # [rad / sqrt(m)]


def _clamp(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


class Ugv:
    """True state, command and odometry of the UGV. ``step(dt)`` advances it."""

    def __init__(self, world: WorldSpec, x: float, y: float, yaw: float,
                 rng: np.random.Generator, params: UgvParams | None = None) -> None:
        self.p = params or UgvParams()
        self.world = world
        self.x, self.y, self.yaw = x, y, yaw  # true pose [m], [rad]
        self.v = 0.0  # [m/s] actual
        self.w = 0.0  # [rad/s] actual
        self.cmd = (0.0, 0.0)
        self.collision = False  # touching now
        self.collisions = 0
        self.new_collision: tuple[float, float] | None = None  # where, set on a new contact
        self._blocked = False  # the current contact has been counted
        self.distance = 0.0  # [m] rolled
        self.others: list[Ugv] = []  # the other UGVs of the world
        self.rng = rng
        self.scale_v = 1.0 + rng.normal(0.0, self.p.odo_scale_std)
        self.scale_w = 1.0 + rng.normal(0.0, self.p.odo_turn_scale_std)
        self.odo = [x, y, yaw]  # odometry pose
        self.odo_v = 0.0
        self.odo_w = 0.0
        self._noise_acc = 0.0  # [m] distance since the last odometry noise draw
        r = self.p.radius
        self._lim = world.half - r
        # broad phase: per 1 m cell, the boxes whose footprint comes within r + 0.5 m of it
        self._n = int(math.ceil(world.size))
        self._cells: list[list[tuple[float, ...]]] = [[] for _ in range(self._n * self._n)]
        xx, yy = np.meshgrid(-world.half + np.arange(self._n) + 0.5,
                             -world.half + np.arange(self._n) + 0.5)
        for b in world.obstacles:
            item = (b.x, b.y, math.cos(b.yaw), math.sin(b.yaw), b.w / 2, b.h / 2)
            near = b.distance(xx, yy) < r + 0.5 + math.sqrt(0.5)
            for k in np.flatnonzero(near.ravel()):
                self._cells[int(k)].append(item)

    def command(self, v: float, w: float) -> None:
        p = self.p
        self.cmd = (_clamp(v, -p.speed_max, p.speed_max), _clamp(w, -p.turn_max, p.turn_max))

    def clearance(self, x: float, y: float) -> float:
        """Free distance [m] from the footprint at (x, y) to the nearest box or wall (exact
        below 0.5 m; farther boxes are culled by the cell grid)."""
        lim = self._lim
        best = min(lim - abs(x), lim - abs(y))
        r = self.p.radius
        n = self._n
        for o in self.others:
            d = math.hypot(x - o.x, y - o.y) - r - o.p.radius
            if d < best:
                best = d
        i, j = int(y + self.world.half), int(x + self.world.half)
        if not (0 <= i < n and 0 <= j < n):
            return best
        for bx, by, c, s, hw, hh in self._cells[i * n + j]:
            dx, dy = x - bx, y - by
            lx, ly = abs(c * dx + s * dy) - hw, abs(-s * dx + c * dy) - hh
            d = math.hypot(max(lx, 0.0), max(ly, 0.0)) - r
            if lx < 0 and ly < 0:
                d = max(lx, ly) - r
            if d < best:
                best = d
        return best

    def step(self, dt: float) -> None:
        p = self.p
        vc, wc = self.cmd
        dv = _clamp(vc - self.v, -p.accel_max * dt, p.accel_max * dt)
        dw = _clamp(wc - self.w, -p.alpha_max * dt, p.alpha_max * dt)
        self.v += dv
        self.w += dw
        v, w = self.v, self.w
        if v == 0.0 and w == 0.0:
            self.odo_v = self.odo_w = 0.0
            return
        # exact arc integration
        th = self.yaw
        if abs(w) < 1e-9:
            nx, ny = self.x + v * dt * math.cos(th), self.y + v * dt * math.sin(th)
        else:
            nx = self.x + v / w * (math.sin(th + w * dt) - math.sin(th))
            ny = self.y - v / w * (math.cos(th + w * dt) - math.cos(th))
        nyaw = wrap_angle(th + w * dt)
        free = self.clearance(nx, ny)
        if free < 0.0:
            if not self._blocked:  # a new contact: count it once
                self.collisions += 1
                self.new_collision = (self.x, self.y)
            self._blocked = True
            self.collision = True
            self.v = self.w = 0.0
            self.cmd = (0.0, 0.0)
            self.odo_v = self.odo_w = 0.0
            return
        self.collision = free < 0.01
        if free >= 0.02:
            self._blocked = False
        self.x, self.y, self.yaw = nx, ny, nyaw
        self.distance += abs(v) * dt
        self._odometry(v, w, dt)

    def _odometry(self, v: float, w: float, dt: float) -> None:
        vm, wm = v * self.scale_v, w * self.scale_w
        o = self.odo
        o[0] += vm * dt * math.cos(o[2] + 0.5 * wm * dt)
        o[1] += vm * dt * math.sin(o[2] + 0.5 * wm * dt)
        o[2] = wrap_angle(o[2] + wm * dt)
        self.odo_v, self.odo_w = vm, wm
        self._noise_acc += abs(v) * dt
        if self._noise_acc >= 0.05:  # draw the random walk every 5 cm rolled
            k = math.sqrt(self._noise_acc)
            e = self.rng.standard_normal(3)
            o[0] += self.p.odo_noise * k * float(e[0])
            o[1] += self.p.odo_noise * k * float(e[1])
            o[2] = wrap_angle(o[2] + self.p.odo_yaw_noise * k * float(e[2]))
            self._noise_acc = 0.0
