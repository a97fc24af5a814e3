"""``MavlinkUav``: the seam's UAV driver as a PX4 offboard client over pymavlink, with the
downward camera over ROS 2.

Why pymavlink and not MAVSDK: the seam is synchronous and "returns at once", the robot layer
already runs its own 20 Hz loop, and offboard control needs nothing but setpoint streaming, a
handful of COMMAND_LONGs and the telemetry stream; pymavlink does that in-process with no event
loop or native server, and lets this driver own the setpoint stream (PX4's >= 2 Hz rule).
MAVSDK, PX4's own SDK, is used as the independent client that proves the simulated vehicle
flies like PX4 (tests/ros/test_sim_px4.py).

    takeoff   MAV_CMD_NAV_TAKEOFF (AUTO.TAKEOFF), or an offboard setpoint when already flying
    set_*     SET_POSITION_TARGET_LOCAL_NED, re-sent every ``setpoint_period`` of the clock,
              then DO_SET_MODE OFFBOARD (PX4 accepts it only once setpoints stream)
    hold      DO_SET_MODE AUTO.LOITER (PX4 Hold; the fail-safe path), stream stopped
    land      MAV_CMD_NAV_LAND (AUTO.LAND; PX4 disarms on touchdown)

Frames: arena ENU <-> PX4 local NED with its origin at ``local_origin`` (conversions.py).
The link's watchdog is any message from the vehicle; commands to an absent vehicle are refused.
"""

from __future__ import annotations

import math
import threading
import time
from typing import Any

from multibot.domain.errors import RobotLostError, SafetyError
from multibot.robots.interface import (
    CameraImage,
    FlightMode,
    Imu,
    Odometry,
    Pose,
    RobotStatus,
    Twist,
    UavDriver,
)
from multibot.ros import conversions as conv
from multibot.ros import px4
from multibot.ros.config import UavSettings
from multibot.ros.node import Heartbeat, LazyCamera, Link, PoseHistory, RosClock, RosRuntime
from multibot.ros.px4 import mavlink


def _finite(*values: float) -> None:
    for v in values:
        if not isinstance(v, int | float) or isinstance(v, bool) or not math.isfinite(v):
            raise SafetyError(f"setpoint {v!r} is not a finite number")


class MavlinkUav(UavDriver):
    name = "uav"

    def __init__(self, settings: UavSettings, clock: RosClock, watchdog: float,
                 runtime: RosRuntime | None = None, name: str = "uav") -> None:
        from pymavlink import mavutil

        self.settings = s = settings
        self.name = name
        self._clock = clock
        self._heartbeat = Heartbeat()  # the receiving thread's: silence as of its reads
        self.link = Link(name, f"MAVLink on {s.mavlink_url}", watchdog,
                         self._heartbeat.read_until)
        self._conn = mavutil.mavlink_connection(s.mavlink_url, source_system=s.source_system,
                                                source_component=mavlink.MAV_COMP_ID_MISSIONPLANNER)
        self._target = s.system_id
        self._lock = threading.Lock()
        self._acks: dict[int, int] = {}
        self._ack_event = threading.Condition(self._lock)
        self._msgs: dict[str, Any] = {}
        self._armed = False
        self._mode: FlightMode = FlightMode.LANDED
        self._custom = 0
        self._setpoint: tuple[int, tuple[float, ...]] | None = None  # (mask, values), NED
        self._sent_at = -math.inf  # [s clock]
        self._offboard_asked = -math.inf  # [s wall]
        self.history = PoseHistory()
        self._stop = threading.Event()
        self._threads = [threading.Thread(target=self._receive, name="mavlink-rx", daemon=True),
                         threading.Thread(target=self._stream, name="mavlink-tx", daemon=True)]
        for t in self._threads:
            t.start()
        self._camera = None if runtime is None or s.camera is None else LazyCamera(
            runtime, s.camera, self.history, self._clamp)

    # ------------------------------------------------------------------ receiving
    def _receive(self) -> None:
        while not self._stop.is_set():
            self._heartbeat.beat()
            try:
                msg = self._conn.recv_match(blocking=True, timeout=0.05)
            except OSError:
                if self._stop.is_set():
                    return
                time.sleep(0.05)
                continue
            if msg is None or msg.get_srcSystem() != self._target:
                continue
            kind = msg.get_type()
            self.link.touch()
            with self._lock:
                self._msgs[kind] = msg
                if kind == "HEARTBEAT":
                    self._armed = bool(msg.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
                    self._custom = msg.custom_mode
                elif kind == "EXTENDED_SYS_STATE":
                    self._mode = px4.FLIGHT_MODE.get(msg.landed_state, self._mode)
                elif kind == "COMMAND_ACK":
                    self._acks[msg.command] = msg.result
                    self._ack_event.notify_all()
            if kind in ("LOCAL_POSITION_NED", "ATTITUDE"):
                self._remember_pose(kind)

    def _remember_pose(self, kind: str) -> None:
        """A pose for the camera's history at each ATTITUDE's time (the attitude decides where
        a pixel lands; it can turn at several rad/s): never a position with an older attitude."""
        with self._lock:
            pos, att = self._msgs.get("LOCAL_POSITION_NED"), self._msgs.get("ATTITUDE")
        if pos is None or att is None or (kind == "LOCAL_POSITION_NED"
                                          and pos.time_boot_ms != att.time_boot_ms):
            return
        odo = self._odometry_now()
        if odo is not None:
            self.history.add(att.time_boot_ms / 1000.0, odo.pose)

    # ------------------------------------------------------------------ sending
    def _stream(self) -> None:
        """PX4's rule: keep setpoints coming (>= 2 Hz) while in offboard."""
        while not self._stop.wait(0.005):
            with self._lock:
                setpoint = self._setpoint
            if setpoint is None or not self._clock.ticking:
                continue
            if self._clock.now() - self._sent_at >= self.settings.setpoint_period:
                self._send_setpoint(*setpoint)

    def _send_setpoint(self, mask: int, v: tuple[float, ...]) -> None:
        now = self._clock.now()
        self._sent_at = now
        self._conn.mav.set_position_target_local_ned_send(
            int(now * 1000) & 0xFFFFFFFF, self._target, 1, mavlink.MAV_FRAME_LOCAL_NED, mask,
            *v[:3], *v[3:6], 0.0, 0.0, 0.0, v[6], v[7])

    def _command(self, command: int, *params: float, wait: bool = True) -> int | None:
        p = list(params) + [0.0] * (7 - len(params))
        with self._lock:
            self._acks.pop(command, None)
        self._conn.mav.command_long_send(self._target, 1, command, 0, *p)
        if not wait:
            return None
        deadline = time.monotonic() + self.settings.ack_timeout
        with self._lock:
            while command not in self._acks:
                left = deadline - time.monotonic()
                if left <= 0:
                    raise RobotLostError(f"the {self.name.upper()} did not answer command "
                                         f"{command} within {self.settings.ack_timeout:g} s")
                self._ack_event.wait(left)
            return self._acks.pop(command)

    def _require(self, command: int, *params: float, what: str) -> None:
        result = self._command(command, *params)
        if result != mavlink.MAV_RESULT_ACCEPTED:
            raise SafetyError(f"the UAV refused to {what} "
                              f"({px4.RESULT_NAMES.get(result, result)})")

    def _offboard(self, mask: int, values: tuple[float, ...]) -> None:
        self.link.require()
        with self._lock:
            if not self._armed:
                raise SafetyError("UAV is disarmed: arm it before a setpoint")
            self._setpoint = (mask, values)
        self._send_setpoint(mask, values)
        if px4.split_mode(self._custom)[0] != px4.MAIN_OFFBOARD and \
                time.monotonic() - self._offboard_asked > 0.2:
            self._offboard_asked = time.monotonic()
            self._command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                          px4.MAIN_OFFBOARD, 0, wait=False)

    def _to_ned(self, x: float, y: float, z: float) -> tuple[float, float, float]:
        ox, oy = self.settings.local_origin
        return conv.enu_to_ned(x - ox, y - oy, z)

    # ------------------------------------------------------------------ seam: commands
    def arm(self) -> None:
        self.link.require()
        if self._armed:
            return
        self._require(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0, what="arm")
        with self._lock:
            self._armed = True

    def disarm(self) -> None:
        self.link.require()
        if not self._armed:
            return
        self._require(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0.0, what="disarm")
        with self._lock:
            self._armed, self._setpoint = False, None

    def takeoff(self, altitude: float) -> None:
        _finite(altitude)
        self.link.require()
        if not self._armed:
            raise SafetyError("UAV is disarmed: arm it before takeoff")
        if self._mode in (FlightMode.FLYING, FlightMode.TAKING_OFF):
            p = self.odometry().pose
            self.set_position(p.x, p.y, altitude)
            return
        home = self._msgs.get("HOME_POSITION")
        amsl = (home.altitude / 1000.0 if home is not None else conv.PX4_HOME.alt) + altitude
        with self._lock:
            self._setpoint = None
        self._require(mavlink.MAV_CMD_NAV_TAKEOFF, -1, 0, 0, math.nan, math.nan, math.nan,
                      amsl, what="take off")
        with self._lock:
            self._mode = FlightMode.TAKING_OFF

    def land(self) -> None:
        with self._lock:
            self._setpoint = None
        if not self.link.present():
            return
        if self._mode is FlightMode.LANDED:
            if self._armed:
                self._command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0.0, wait=False)
            return
        self._require(mavlink.MAV_CMD_NAV_LAND, 0, 0, 0, math.nan, math.nan, math.nan, math.nan,
                      what="land")
        with self._lock:
            self._mode = FlightMode.LANDING

    def set_position(self, x: float, y: float, z: float, yaw: float | None = None) -> None:
        _finite(x, y, z, *(() if yaw is None else (yaw,)))
        mask = px4.POSITION_MASK | (px4.IGNORE_YAW if yaw is None else 0)
        ned_yaw = 0.0 if yaw is None else conv.yaw_enu_to_ned(float(yaw))
        self._offboard(mask, (*self._to_ned(x, y, z), 0.0, 0.0, 0.0, ned_yaw, 0.0))

    def set_velocity(self, vx: float, vy: float, vz: float, yaw_rate: float = 0.0) -> None:
        _finite(vx, vy, vz, yaw_rate)
        if self._mode is FlightMode.LANDED and vz <= 0.0:
            return  # on the ground, nothing to do (as the simulator's driver)
        self._offboard(px4.VELOCITY_MASK, (0.0, 0.0, 0.0, *conv.enu_to_ned(vx, vy, vz), 0.0,
                                           -float(yaw_rate)))

    def hold(self) -> None:
        """PX4 Hold (AUTO.LOITER) at once; never refused, never waits (a stop path)."""
        with self._lock:
            self._setpoint = None
        if self._mode is FlightMode.LANDED:
            return
        self._command(mavlink.MAV_CMD_DO_SET_MODE, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED,
                      px4.MAIN_AUTO, px4.AUTO_LOITER, wait=False)

    # ------------------------------------------------------------------ seam: state
    def _clamp(self, stamp: float) -> float:
        try:
            return min(stamp, self._clock.now())
        except RobotLostError:
            return stamp

    def _odometry_now(self) -> Odometry | None:
        with self._lock:
            pos, att = self._msgs.get("LOCAL_POSITION_NED"), self._msgs.get("ATTITUDE")
        if pos is None or att is None:
            return None
        ox, oy = self.settings.local_origin
        x, y, z = conv.ned_to_enu(pos.x, pos.y, pos.z)
        vx, vy, vz = conv.ned_to_enu(pos.vx, pos.vy, pos.vz)
        roll, pitch, yaw = conv.euler_ned_to_enu(att.roll, att.pitch, att.yaw)
        stamp = max(pos.time_boot_ms, att.time_boot_ms) / 1000.0
        return Odometry(stamp, Pose(x + ox, y + oy, z, roll, pitch, yaw),
                        Twist(vx, vy, vz, -att.yawspeed))

    def odometry(self) -> Odometry:
        odo = self._odometry_now()
        if odo is None:
            raise RobotLostError(self.link.why_absent())
        stamp = self._clamp(odo.stamp)
        return odo if stamp == odo.stamp else Odometry(stamp, odo.pose, odo.twist)

    def imu(self) -> Imu:
        m = self._msgs.get("HIGHRES_IMU")
        if m is None:
            raise RobotLostError(self.link.why_absent())
        gyro = conv.frd_to_flu(m.xgyro, m.ygyro, m.zgyro)
        acc = conv.frd_to_flu(m.xacc, m.yacc, m.zacc)
        return Imu(self._clamp(m.time_usec / 1e6), gyro, acc)

    def status(self) -> RobotStatus:
        sys_status = self._msgs.get("SYS_STATUS")
        battery = 1.0 if sys_status is None or sys_status.battery_remaining < 0 else \
            max(0.0, min(1.0, sys_status.battery_remaining / 100.0))
        pos = self._msgs.get("LOCAL_POSITION_NED")
        return RobotStatus(self._clamp(self._clock.now()), armed=self._armed, mode=self._mode,
                           battery=battery,
                           extra={"altitude": 0.0 if pos is None else -pos.z,
                                  "px4_mode": float(self._custom),
                                  "link_age": min(self.link.age(), 1e9)})

    def missing(self) -> list[str]:
        """The telemetry not heard yet that the seam's answers need (empty: ready)."""
        with self._lock:
            return [k for k in ("HEARTBEAT", "EXTENDED_SYS_STATE", "LOCAL_POSITION_NED",
                                "ATTITUDE", "HOME_POSITION") if k not in self._msgs]

    @property
    def px4_mode(self) -> str:
        return px4.mode_name(self._custom)

    def camera(self) -> CameraImage | None:
        return None if self._camera is None else self._camera.latest()

    def close(self) -> None:
        self._stop.set()
        for t in self._threads:
            t.join(timeout=1.0)
        if self._camera is not None:
            self._camera.close()
        self._conn.close()
