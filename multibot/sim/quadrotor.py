"""A rigid-body quadrotor under a PX4-style cascaded controller (position > velocity > attitude >
rate), stepped at a fixed rate.

Dynamics (Mahony, Kumar & Corke, "Multirotor Aerial Vehicles", IEEE RAM 2012): thrust T along
the body z axis, gravity, linear drag ``-c v``; attitude as Z-Y-X Euler angles with body rates
(p, q, r) driven by motor torques through a first-order motor lag; ground contact at z = 0.
Controller as PX4's multicopter stack (mc_pos_control, mc_att_control, mc_rate_control): a P
position loop with speed limits, a PI velocity loop producing an acceleration setpoint limited by
the maximum tilt, the acceleration mapped to a thrust vector (roll/pitch setpoints and collective
thrust), a P attitude loop and a P rate loop. ``hold()`` is PX4's Hold: brake at the tilt limit,
then hold the point where the vehicle came to rest (it never flies back to where it was told).

Pure Python floats on purpose: one step is ~100 flops, far cheaper than numpy's per-call cost on
3-vectors, which is what lets the simulator run hundreds of times faster than real time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from multibot.domain.angles import wrap_angle
from multibot.robots.interface import FlightMode

G = 9.81  # [m/s^2]
OUTER_DIV = 4  # position/velocity loops at 1/4 of the step rate (60 Hz at 240 Hz), as PX4
BRAKE_GAIN = 6.0  # [1/s] horizontal velocity-loop gain while braking: at the tilt limit down to
# ~1 m/s, then easing off as the attitude can follow (higher gains overshoot through zero speed:
# measured with ``multibot bench stop``)
BRAKE_DONE = 0.3  # [m/s] below this speed a braking vehicle locks its position


@dataclass
class QuadParams:
    mass: float = 1.5  # [kg] (an Iris-class quadrotor)
    inertia: tuple[float, float, float] = (0.029, 0.029, 0.055)  # [kg m^2] diagonal
    drag: float = 0.25  # [N s/m] linear drag coefficient
    thrust_max: float = 2.2 * 1.5 * G  # [N]
    motor_tau: float = 0.03  # [s] thrust/torque first-order lag
    speed_max: float = 4.0  # [m/s] horizontal
    climb_max: float = 2.0  # [m/s]
    descent_max: float = 1.0  # [m/s]
    tilt_max: float = math.radians(35.0)  # [rad]
    yaw_rate_max: float = math.radians(120.0)  # [rad/s]
    altitude_max: float = 30.0  # [m] physical ceiling of the simulated vehicle
    kp_pos: float = 1.0  # [1/s]
    kp_vel: float = 3.0  # [1/s]
    ki_vel: float = 0.8  # [1/s^2]
    kp_att: float = 7.0  # [1/s]
    kp_rate: float = 20.0  # [1/s]
    land_speed: float = 0.7  # [m/s]


def _clamp(x: float, lo: float, hi: float) -> float:
    return lo if x < lo else hi if x > hi else x


class Quadrotor:
    """State, setpoints and the cascaded controller of one quadrotor. ``step(dt)`` advances it."""

    def __init__(self, x: float, y: float, yaw: float, params: QuadParams | None = None) -> None:
        self.p = params or QuadParams()
        self.pos = [x, y, 0.0]  # [m]
        self.vel = [0.0, 0.0, 0.0]  # [m/s] arena frame
        self.att = [0.0, 0.0, yaw]  # roll, pitch, yaw [rad]
        self.rates = [0.0, 0.0, 0.0]  # body p, q, r [rad/s]
        self.acc = [0.0, 0.0, 0.0]  # [m/s^2] last linear acceleration (arena frame)
        self.thrust = 0.0  # [N] actual (after the motor lag)
        self.torque = [0.0, 0.0, 0.0]  # [N m] actual
        self.armed = False
        self.mode = FlightMode.LANDED
        self.pos_sp: list[float] | None = [x, y, 0.0]
        self.vel_sp = [0.0, 0.0, 0.0]
        self.yaw_sp = yaw
        self.yaw_rate_sp: float | None = None
        self.braking = False  # hold(): braking to rest, then a position lock there
        self.vel_int = [0.0, 0.0, 0.0]
        self.energy = 0.0  # [N s] thrust impulse spent by the motors (battery model)
        self.wind = [0.0, 0.0, 0.0]  # [m/s] air velocity (drag acts on the airspeed)
        self._outer_count = 0
        self._roll_sp = self._pitch_sp = 0.0
        self._az = G
        self._tan_tilt = math.tan(self.p.tilt_max)

    # ------------------------------------------------------------------ commands
    def set_position(self, x: float, y: float, z: float, yaw: float | None) -> None:
        self.braking = False
        self.pos_sp = [x, y, _clamp(z, 0.0, self.p.altitude_max)]
        self.yaw_rate_sp = None
        if yaw is not None:
            self.yaw_sp = wrap_angle(yaw)

    def set_velocity(self, vx: float, vy: float, vz: float, yaw_rate: float) -> None:
        self.braking = False
        self.pos_sp = None
        self.vel_sp = [vx, vy, vz]
        self.yaw_rate_sp = _clamp(yaw_rate, -self.p.yaw_rate_max, self.p.yaw_rate_max)

    def hold(self) -> None:
        """Brake at the tilt limit (zero velocity set-point, saturated loop), then hold the
        point where the vehicle came to rest."""
        self.pos_sp = None
        self.vel_sp = [0.0, 0.0, 0.0]
        self.yaw_rate_sp = None
        self.yaw_sp = self.att[2]
        self.braking = True
        # the horizontal integrator holds the cruise's drag compensation: kept, it would push
        # the stopped vehicle on (0.1 m at 4 m/s); in hold it builds up again against any wind
        self.vel_int[0] = self.vel_int[1] = 0.0
        if self.on_ground or math.sqrt(sum(v * v for v in self.vel)) < BRAKE_DONE:
            self._lock_here()

    def _lock_here(self) -> None:
        self.braking = False
        self.pos_sp = [self.pos[0], self.pos[1], max(self.pos[2], 0.0)]

    @property
    def on_ground(self) -> bool:
        return self.pos[2] <= 1e-6 and self.vel[2] <= 1e-6

    # ------------------------------------------------------------------ control
    def _velocity_setpoint(self) -> tuple[float, float, float]:
        p = self.p
        if self.mode is FlightMode.LANDING:
            sp = self.pos_sp or self.pos
            vx, vy = p.kp_pos * (sp[0] - self.pos[0]), p.kp_pos * (sp[1] - self.pos[1])
            vz = -p.land_speed if self.pos[2] > 0.3 else -0.4
        elif self.pos_sp is not None:
            sp = self.pos_sp
            vx, vy = p.kp_pos * (sp[0] - self.pos[0]), p.kp_pos * (sp[1] - self.pos[1])
            vz = p.kp_pos * 1.2 * (sp[2] - self.pos[2])
        else:
            vx, vy, vz = self.vel_sp
        h = math.hypot(vx, vy)
        if h > p.speed_max:
            vx, vy = vx * p.speed_max / h, vy * p.speed_max / h
        return vx, vy, _clamp(vz, -p.descent_max, p.climb_max)

    def _outer(self, dt: float) -> None:
        """Position and velocity loops (PX4 mc_pos_control, run at 1/OUTER_DIV of the step
        rate): velocity PI -> acceleration setpoint limited by the tilt -> roll/pitch setpoints
        in the heading frame and the vertical specific force ``_az`` [m/s^2]."""
        p = self.p
        v = self.vel
        if self.braking and math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) < BRAKE_DONE:
            self._lock_here()
        vsp = self._velocity_setpoint()
        acc = [0.0, 0.0, 0.0]
        for i in range(3):
            err = vsp[i] - self.vel[i]
            if abs(err) < 0.5:  # conditional integration: no wind-up while accelerating
                self.vel_int[i] = _clamp(self.vel_int[i] + p.ki_vel * err * dt, -3.0, 3.0)
            kp = BRAKE_GAIN if self.braking and i < 2 else p.kp_vel
            acc[i] = kp * err + self.vel_int[i]
        acc[2] = _clamp(acc[2], -0.7 * G, 0.8 * G)
        amax = (G + acc[2]) * self._tan_tilt
        ah = math.hypot(acc[0], acc[1])
        if ah > amax:
            acc[0], acc[1] = acc[0] * amax / ah, acc[1] * amax / ah
        yaw = self.att[2]
        cy, sy = math.cos(yaw), math.sin(yaw)
        ax, ay = cy * acc[0] + sy * acc[1], -sy * acc[0] + cy * acc[1]
        az = G + acc[2]
        self._pitch_sp = math.atan2(ax, az)
        self._roll_sp = math.atan2(-ay * math.cos(self._pitch_sp), az)
        self._az = az
        if self.yaw_rate_sp is not None:
            self.yaw_sp = wrap_angle(self.yaw_sp + self.yaw_rate_sp * dt)
            if abs(wrap_angle(self.yaw_sp - yaw)) > 0.3:  # do not run away from a slow vehicle
                self.yaw_sp = wrap_angle(yaw + math.copysign(0.3, wrap_angle(self.yaw_sp - yaw)))

    def _control(self, dt: float) -> tuple[float, float, float, float]:
        """Cascade: returns the commanded thrust [N] and body torques [N m]."""
        p = self.p
        if self._outer_count % OUTER_DIV == 0:
            self._outer(dt * OUTER_DIV)
        self._outer_count += 1
        roll, pitch, yaw = self.att
        thrust = p.mass * self._az / max(math.cos(roll) * math.cos(pitch), 0.5)
        # attitude P -> rate setpoints (small-angle Euler-rate mapping) -> rate P -> torques
        kr = p.kp_rate
        yaw_rate = _clamp(p.kp_att * 0.5 * wrap_angle(self.yaw_sp - yaw), -p.yaw_rate_max,
                          p.yaw_rate_max)
        jx, jy, jz = p.inertia
        w = self.rates
        return (_clamp(thrust, 0.0, p.thrust_max),
                jx * kr * (p.kp_att * (self._roll_sp - roll) - w[0]),
                jy * kr * (p.kp_att * (self._pitch_sp - pitch) - w[1]),
                jz * kr * 0.5 * (yaw_rate - w[2]))

    # ------------------------------------------------------------------ physics
    def step(self, dt: float) -> None:
        """Advance ``dt`` [s]: controller, motor lag, rigid-body integration, ground contact."""
        p = self.p
        if not self.armed and self.on_ground:  # resting: wind does not move a landed UAV
            self.vel = [0.0, 0.0, 0.0]
            self.rates = [0.0, 0.0, 0.0]
            self.acc = [0.0, 0.0, 0.0]
            self.thrust = 0.0
            self.vel_int = [0.0, 0.0, 0.0]
            return
        if self.armed:
            t_cmd, tx, ty, tz = self._control(dt)
        else:
            t_cmd, tx, ty, tz = 0.0, 0.0, 0.0, 0.0
        k = dt / (p.motor_tau + dt)
        self.thrust += k * (t_cmd - self.thrust)
        tq = self.torque
        tq[0] += k * (tx - tq[0])
        tq[1] += k * (ty - tq[1])
        tq[2] += k * (tz - tq[2])
        roll, pitch, yaw = self.att
        cr, sr = math.cos(roll), math.sin(roll)
        cp, sp = math.cos(pitch), math.sin(pitch)
        cy, sy = math.cos(yaw), math.sin(yaw)
        # body z axis in the arena frame (third column of R = Rz Ry Rx)
        zx, zy, zz = cy * sp * cr + sy * sr, sy * sp * cr - cy * sr, cp * cr
        f = self.thrust / p.mass
        c = p.drag / p.mass
        v, wind = self.vel, self.wind
        acc = [f * zx - c * (v[0] - wind[0]), f * zy - c * (v[1] - wind[1]),
               f * zz - G - c * (v[2] - wind[2])]
        # angular dynamics: J w' = tau - w x J w
        jx, jy, jz = p.inertia
        w = self.rates
        w[0] += dt * (tq[0] - (jz - jy) * w[1] * w[2]) / jx
        w[1] += dt * (tq[1] - (jx - jz) * w[0] * w[2]) / jy
        w[2] += dt * (tq[2] - (jy - jx) * w[0] * w[1]) / jz
        tp = sp / cp
        self.att[0] = roll + dt * (w[0] + sr * tp * w[1] + cr * tp * w[2])
        self.att[1] = pitch + dt * (cr * w[1] - sr * w[2])
        self.att[2] = wrap_angle(yaw + dt * (sr * w[1] + cr * w[2]) / cp)
        pos = self.pos
        v[0] += acc[0] * dt
        v[1] += acc[1] * dt
        v[2] += acc[2] * dt
        pos[0] += v[0] * dt
        pos[1] += v[1] * dt
        pos[2] += v[2] * dt
        self.acc = acc
        self.energy += self.thrust * dt
        if self.pos[2] <= 0.0:  # ground contact: no penetration, friction stops sliding
            self.pos[2] = 0.0
            if v[2] < 0.0:
                v[0] = v[1] = v[2] = 0.0
                self.acc = [0.0, 0.0, 0.0]
            if f < G:
                self.att[0] *= 0.5
                self.att[1] *= 0.5
                w[0] = w[1] = w[2] = 0.0
                v[0] = v[1] = 0.0
        if self.mode is not FlightMode.FLYING:
            self._update_mode()

    def _update_mode(self) -> None:
        z = self.pos[2]
        if self.mode is FlightMode.TAKING_OFF:
            if self.pos_sp is None:  # velocity control took over: flying once off the ground
                if z > 0.15:
                    self.mode = FlightMode.FLYING
            elif abs(z - self.pos_sp[2]) < 0.15:
                self.mode = FlightMode.FLYING
        elif self.mode is FlightMode.LANDED and z > 0.15:
            self.mode = FlightMode.FLYING
        elif self.mode is FlightMode.LANDING and z <= 1e-6:
            self.mode = FlightMode.LANDED
            self.armed = False
            self.thrust = 0.0
            self.pos_sp = [self.pos[0], self.pos[1], 0.0]
            self.vel_int = [0.0, 0.0, 0.0]
