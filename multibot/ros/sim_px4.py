"""The simulator's UAV as a PX4-SITL-like MAVLink vehicle on UDP (what PX4 SITL is to Gazebo).

It sends from 127.0.0.1 to the ports PX4 SITL sends to (14540: offboard API, 14550: ground
station) and answers on the socket each message came in on. Several UAVs are numbered as PX4's
multi-vehicle SITL numbers its instances (``px4-rc.mavlink``): instance i (0, 1, ...) has
MAVLink system id i + 1 and sends its offboard stream to 14540 + i; every instance sends its
ground-station stream to 14550 (a GCS tells them apart by system id).

What it does is what MAVSDK needs of a PX4 autopilot (found by removing one message at a time;
issue 10): HEARTBEAT (PX4, quadrotor, PX4 mode in ``custom_mode``), COMMAND_ACK for every
command, SYS_STATUS with sensor health, HOME_POSITION, EXTENDED_SYS_STATE, GLOBAL_POSITION_INT,
LOCAL_POSITION_NED, ATTITUDE, HIGHRES_IMU, AUTOPILOT_VERSION, the parameter protocol, an empty
mission list, TIMESYNC. Commands for another system id are ignored.
Position and attitude go out with every state estimate (60 Hz of sim time, as PX4 streams
ATTITUDE at 100+ Hz): a camera frame's pose must be known at its own tick, since the attitude
can turn at several rad/s and 30 Hz samples put a floor fix metres off at 9 m altitude.

PX4's offboard rules (STYLE.md §17): OFFBOARD is accepted only while SET_POSITION_TARGET_LOCAL_NED
streams (a setpoint within ``offboard_timeout`` of simulated time, i.e. >= 2 Hz); when the stream
stops the vehicle fails safe to AUTO.LOITER (hold) and lands after ``failsafe_land_after``.
Telemetry times are simulated time (``time_boot_ms``), as PX4 SITL in lock-step.
"""

from __future__ import annotations

import math
import select
import threading
import time
from typing import Any

from multibot.domain.errors import SafetyError
from multibot.robots.interface import FlightMode
from multibot.ros import conversions as conv
from multibot.ros import px4
from multibot.ros.px4 import mavlink
from multibot.sim.drivers import sim_team
from multibot.sim.simulator import Simulator

PORTS = (14540, 14550)  # PX4 SITL: offboard API, ground station
OFFBOARD_PORT, GCS_PORT = PORTS


def instance_ports(instance: int) -> tuple[int, int]:
    """PX4 SITL's remote UDP ports for vehicle ``instance`` (0-based): offboard API, GCS."""
    return OFFBOARD_PORT + instance, GCS_PORT
SENSORS = (0x1 | 0x2 | 0x4 | 0x8 | 0x20 | 0x400 | 0x800 | 0x1000 | 0x2000 | 0x4000 | 0x8000
           | 0x200000 | 0x2000000 | 0x10000000)  # gyro ... motors, AHRS, battery, pre-arm
CAPABILITIES = (mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_FLOAT
                | mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
                | mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_INT
                | mavlink.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                | mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE
                | mavlink.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
                | mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2)
PX4_VERSION = (1 << 24) | (15 << 16) | (0 << 8) | 255  # v1.15.0 release
# (sim period [s], wall period [s]): sent when either has passed
RATES = {"heartbeat": (1.0, 0.25), "sys_status": (1.0, 0.5), "extended": (0.1, 0.5),
         "home": (2.0, 1.0), "gps": (1.0, 1.0)}
ACCEPTED, DENIED = mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_DENIED
REJECTED, UNSUPPORTED = mavlink.MAV_RESULT_TEMPORARILY_REJECTED, mavlink.MAV_RESULT_UNSUPPORTED


class Px4Vehicle:
    """One simulated quadrotor behind MAVLink; ``start()`` runs it in a thread."""

    def __init__(self, sim: Simulator, *, robot: str | None = None, system_id: int = 1,
                 host: str = "127.0.0.1", ports: tuple[int, ...] = PORTS,
                 geo: conv.GeoOrigin = conv.PX4_HOME, local_origin: tuple[float, float] = (0, 0),
                 offboard_timeout: float = 0.5, failsafe_land_after: float = 5.0) -> None:
        self.sim = sim
        self.robot = robot if robot is not None else next(iter(sim.quads))
        self.uav = sim_team(sim).uavs()[self.robot]
        self.system_id = system_id
        self.host, self.ports, self.geo = host, ports, geo
        self.origin = local_origin
        self.offboard_timeout = offboard_timeout  # [s sim]
        self.failsafe_land_after = failsafe_land_after  # [s sim]
        self.params = {"MIS_TAKEOFF_ALT": 2.5, "COM_OF_LOSS_T": offboard_timeout,
                       "MPC_XY_VEL_MAX": sim.config.quad.speed_max,
                       "MPC_Z_VEL_MAX_UP": sim.config.quad.climb_max,
                       "MPC_Z_VEL_MAX_DN": sim.config.quad.descent_max,
                       "MPC_LAND_SPEED": sim.config.quad.land_speed}
        self.mode = px4.custom_mode(px4.MAIN_AUTO, px4.AUTO_LOITER)
        self.home = self._arena_xyz()
        self._setpoint: tuple[str, tuple[float, ...]] | None = None
        self._setpoint_time: float | None = None  # [s sim]
        self._failsafe_since: float | None = None
        self._links: list[Any] = []
        self._sent: dict[str, tuple[float, float]] = {}
        self._estimate_sent = -1.0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.log: list[tuple[float, str]] = []  # (sim time, text): mode changes, failsafes

    # ------------------------------------------------------------------ life cycle
    def start(self) -> None:
        from pymavlink import mavutil

        self._links = [mavutil.mavlink_connection(f"udpout:{self.host}:{port}",
                                                  source_system=self.system_id,
                                                  source_component=1) for port in self.ports]
        self._stop.clear()
        self._sent.clear()
        self._thread = threading.Thread(target=self._run, name=f"sim-px4-{self.robot}",
                                        daemon=True)
        self._thread.start()

    def close(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None
        for link in self._links:
            link.close()
        self._links = []

    @property
    def running(self) -> bool:
        return self._thread is not None

    # ------------------------------------------------------------------ loop
    def _run(self) -> None:
        while not self._stop.is_set():
            ready, _, _ = select.select([link.port for link in self._links], [], [], 0.001)
            for link in self._links:
                if link.port in ready:
                    for _ in range(64):
                        msg = link.recv_msg()
                        if msg is None:
                            break
                        self._handle(link, msg)
            self._failsafe()
            self._telemetry()

    def _due(self, name: str) -> bool:
        sim_period, wall_period = RATES[name]
        now_sim, now_wall = self.sim.time, time.monotonic()
        last = self._sent.get(name)
        if last is not None and now_sim - last[0] < sim_period and now_wall - last[1] < wall_period:
            return False
        self._sent[name] = (now_sim, now_wall)
        return True

    def _each(self, send: str, *args: Any, **kwargs: Any) -> None:
        for link in self._links:
            getattr(link.mav, send)(*args, **kwargs)

    # ------------------------------------------------------------------ state
    def _arena_xyz(self) -> tuple[float, float, float]:
        p = self.uav.odometry().pose
        return p.x, p.y, p.z

    def _to_arena(self, n: float, e: float, d: float) -> tuple[float, float, float]:
        x, y, z = conv.ned_to_enu(n, e, d)
        return x + self.origin[0], y + self.origin[1], z

    def _to_ned(self, x: float, y: float, z: float) -> tuple[float, float, float]:
        return conv.enu_to_ned(x - self.origin[0], y - self.origin[1], z)

    def _set_mode(self, main: int, sub: int = 0) -> None:
        new = px4.custom_mode(main, sub)
        if new != self.mode:
            self.mode = new
            self.log.append((self.sim.time, px4.mode_name(new)))

    def _is(self, main: int, sub: int = 0) -> bool:
        return px4.split_mode(self.mode) == (main, sub)

    def _status_text(self, severity: int, text: str) -> None:
        self.log.append((self.sim.time, text))
        self._each("statustext_send", severity, text.encode()[:50])

    # ------------------------------------------------------------------ in
    def _handle(self, link: Any, msg: Any) -> None:
        if getattr(msg, "target_system", 0) not in (0, self.system_id):
            return  # for another vehicle (a GCS on 14550 hears them all)
        kind = msg.get_type()
        if kind in ("COMMAND_LONG", "COMMAND_INT"):
            self._command(link, msg)
        elif kind == "SET_POSITION_TARGET_LOCAL_NED":
            self._on_setpoint(msg)
        elif kind == "PARAM_REQUEST_LIST":
            for i, param in enumerate(self.params):
                self._param(link, param, i)
        elif kind == "PARAM_REQUEST_READ":
            names = list(self.params)
            wanted: str | None = msg.param_id if msg.param_index < 0 else (
                names[msg.param_index] if msg.param_index < len(names) else None)
            if wanted in self.params:
                self._param(link, wanted, names.index(wanted))
        elif kind == "PARAM_SET":
            if msg.param_id in self.params and math.isfinite(msg.param_value):
                self.params[msg.param_id] = float(msg.param_value)
                self._param(link, msg.param_id, list(self.params).index(msg.param_id))
        elif kind == "MISSION_REQUEST_LIST":
            link.mav.mission_count_send(msg.get_srcSystem(), msg.get_srcComponent(), 0,
                                        getattr(msg, "mission_type", 0))
        elif kind in ("MISSION_CLEAR_ALL", "MISSION_COUNT"):
            ok = kind == "MISSION_CLEAR_ALL" or msg.count == 0
            link.mav.mission_ack_send(msg.get_srcSystem(), msg.get_srcComponent(),
                                      mavlink.MAV_MISSION_ACCEPTED if ok
                                      else mavlink.MAV_MISSION_UNSUPPORTED,
                                      getattr(msg, "mission_type", 0))
        elif kind == "TIMESYNC" and msg.tc1 == 0:
            link.mav.timesync_send(int(self.sim.time * 1e9), msg.ts1)

    def _param(self, link: Any, name: str, index: int) -> None:
        link.mav.param_value_send(name.encode(), self.params[name],
                                  mavlink.MAV_PARAM_TYPE_REAL32, len(self.params), index)

    def _on_setpoint(self, msg: Any) -> None:
        if msg.coordinate_frame != mavlink.MAV_FRAME_LOCAL_NED:
            return
        mask = msg.type_mask
        if not mask & px4.IGNORE_POS:
            yaw = None if mask & px4.IGNORE_YAW else conv.yaw_ned_to_enu(msg.yaw)
            values: tuple[float, ...] = (*self._to_arena(msg.x, msg.y, msg.z),
                                         math.nan if yaw is None else yaw)
            self._setpoint = ("position", values)
        elif not mask & px4.IGNORE_VEL:
            vx, vy, vz = conv.ned_to_enu(msg.vx, msg.vy, msg.vz)
            rate = 0.0 if mask & px4.IGNORE_YAW_RATE else -msg.yaw_rate
            self._setpoint = ("velocity", (vx, vy, vz, rate))
        else:
            return
        if not all(math.isfinite(v) for v in self._setpoint[1][:3]):
            self._setpoint = None
            return
        self._setpoint_time = self.sim.time
        if self._is(px4.MAIN_OFFBOARD):
            self._apply_setpoint()

    def _apply_setpoint(self) -> None:
        if self._setpoint is None:
            return
        kind, v = self._setpoint
        try:
            if kind == "position":
                self.uav.set_position(v[0], v[1], v[2], None if math.isnan(v[3]) else v[3])
            else:
                self.uav.set_velocity(*v)
        except SafetyError:
            pass  # disarmed: PX4 ignores setpoints too

    def _command(self, link: Any, msg: Any) -> None:
        cmd = msg.command
        if msg.get_type() == "COMMAND_INT":
            p = [msg.param1, msg.param2, msg.param3, msg.param4, msg.x / 1e7, msg.y / 1e7, msg.z]
        else:
            p = [msg.param1, msg.param2, msg.param3, msg.param4, msg.param5, msg.param6,
                 msg.param7]
        try:
            result = self._execute(link, cmd, p)
        except SafetyError as exc:
            self._status_text(mavlink.MAV_SEVERITY_CRITICAL, exc.reason)
            result = DENIED
        link.mav.command_ack_send(cmd, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent())

    def _execute(self, link: Any, cmd: int, p: list[float]) -> int:
        status = self.uav.status()
        if cmd == mavlink.MAV_CMD_COMPONENT_ARM_DISARM:
            if p[0] >= 0.5:
                self.uav.arm()
                self.home = self._arena_xyz()  # PX4 sets home on arming
            else:
                self.uav.disarm()
            return ACCEPTED
        if cmd == mavlink.MAV_CMD_NAV_TAKEOFF:
            if not status.armed:
                raise SafetyError("Takeoff denied: disarmed")
            alt = p[6] - self.geo.alt if math.isfinite(p[6]) else self.params["MIS_TAKEOFF_ALT"]
            self.uav.takeoff(alt)
            self._set_mode(px4.MAIN_AUTO, px4.AUTO_TAKEOFF)
            self._failsafe_since = None
            return ACCEPTED
        if cmd == mavlink.MAV_CMD_NAV_LAND:
            self._land()
            return ACCEPTED
        if cmd == mavlink.MAV_CMD_DO_SET_MODE:
            return self._mode_command(int(p[1]), int(p[2]))
        if cmd == mavlink.MAV_CMD_DO_REPOSITION:
            if status.mode is not FlightMode.FLYING:
                return DENIED
            x, y, z = self.geo.to_local(p[4], p[5], p[6])
            self.uav.set_position(x, y, z, None if not math.isfinite(p[3])
                                  else conv.yaw_ned_to_enu(math.radians(p[3])))
            self._set_mode(px4.MAIN_AUTO, px4.AUTO_LOITER)
            self._failsafe_since = None
            return ACCEPTED
        if cmd in (mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES,
                   mavlink.MAV_CMD_GET_HOME_POSITION):
            wanted = int(p[0]) if cmd == mavlink.MAV_CMD_REQUEST_MESSAGE else (
                mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION
                if cmd == mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES
                else mavlink.MAVLINK_MSG_ID_HOME_POSITION)
            return ACCEPTED if self._send_requested(link, wanted) else UNSUPPORTED
        if cmd == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            return ACCEPTED
        return UNSUPPORTED

    def _mode_command(self, main: int, sub: int) -> int:
        self._failsafe_since = None
        if main == px4.MAIN_OFFBOARD:
            age = math.inf if self._setpoint_time is None else self.sim.time - self._setpoint_time
            if age > self.offboard_timeout:
                self._status_text(mavlink.MAV_SEVERITY_WARNING,
                                  "Switching to Offboard is currently not available")
                return REJECTED
            self._set_mode(px4.MAIN_OFFBOARD)
            self._apply_setpoint()
            return ACCEPTED
        if main == px4.MAIN_AUTO and sub == px4.AUTO_LAND:
            self._land()
            return ACCEPTED
        if main == px4.MAIN_AUTO and sub == px4.AUTO_TAKEOFF:
            if not self.uav.status().armed:
                return DENIED
            self.uav.takeoff(self.params["MIS_TAKEOFF_ALT"])
            self._set_mode(px4.MAIN_AUTO, px4.AUTO_TAKEOFF)
            return ACCEPTED
        if main in (px4.MAIN_AUTO, px4.MAIN_POSCTL) and sub in (0, px4.AUTO_LOITER, px4.AUTO_READY):
            self.uav.hold()
            self._set_mode(main, sub)
            return ACCEPTED
        return UNSUPPORTED

    def _land(self) -> None:
        self.uav.land()
        self._set_mode(px4.MAIN_AUTO, px4.AUTO_LAND)
        self._failsafe_since = None

    def _failsafe(self) -> None:
        now = self.sim.time
        if self._is(px4.MAIN_OFFBOARD):
            age = math.inf if self._setpoint_time is None else now - self._setpoint_time
            if age > self.offboard_timeout:
                self.uav.hold()
                self._set_mode(px4.MAIN_AUTO, px4.AUTO_LOITER)
                self._failsafe_since = now
                self._status_text(mavlink.MAV_SEVERITY_CRITICAL,
                                  "Failsafe: offboard signal lost, holding")
        elif self._failsafe_since is not None and now - self._failsafe_since > \
                self.failsafe_land_after:
            self._land()
            self._status_text(mavlink.MAV_SEVERITY_CRITICAL, "Failsafe: landing")
        status = self.uav.status()
        if self._is(px4.MAIN_AUTO, px4.AUTO_TAKEOFF) and status.mode is FlightMode.FLYING:
            self._set_mode(px4.MAIN_AUTO, px4.AUTO_LOITER)
        elif self._is(px4.MAIN_AUTO, px4.AUTO_LAND) and not status.armed:
            self._set_mode(px4.MAIN_AUTO, px4.AUTO_LOITER)

    # ------------------------------------------------------------------ out
    def _send_requested(self, link: Any, msg_id: int) -> bool:
        if msg_id == mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION:
            link.mav.autopilot_version_send(CAPABILITIES, PX4_VERSION, PX4_VERSION, 0, 0,
                                            [0] * 8, [0] * 8, [0] * 8, 0x26AC, 0x11, 1)
        elif msg_id == mavlink.MAVLINK_MSG_ID_HOME_POSITION:
            self._home(link)
        else:
            return False
        return True

    def _home(self, link: Any) -> None:
        lat, lon, alt = self.geo.to_global(*self.home)
        n, e, d = self._to_ned(*self.home)
        link.mav.home_position_send(int(lat * 1e7), int(lon * 1e7), int(alt * 1000), n, e, d,
                                    [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0,
                                    int(self.sim.time * 1e6))

    def _telemetry(self) -> None:
        status = self.uav.status()
        if self._due("heartbeat"):
            main, _ = px4.split_mode(self.mode)
            base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | \
                mavlink.MAV_MODE_FLAG_STABILIZE_ENABLED
            if main in (px4.MAIN_AUTO, px4.MAIN_OFFBOARD):
                base |= mavlink.MAV_MODE_FLAG_AUTO_ENABLED | mavlink.MAV_MODE_FLAG_GUIDED_ENABLED
            if status.armed:
                base |= mavlink.MAV_MODE_FLAG_SAFETY_ARMED
            self._each("heartbeat_send", mavlink.MAV_TYPE_QUADROTOR, mavlink.MAV_AUTOPILOT_PX4,
                       base, self.mode, mavlink.MAV_STATE_ACTIVE if status.armed
                       else mavlink.MAV_STATE_STANDBY)
        if self._due("sys_status"):
            self._each("sys_status_send", SENSORS, SENSORS, SENSORS, 100,
                       int(14800 + 2000 * status.battery), -1, int(100 * status.battery),
                       0, 0, 0, 0, 0, 0)
        if self._due("extended"):
            self._each("extended_sys_state_send", mavlink.MAV_VTOL_STATE_UNDEFINED,
                       mavlink.MAV_LANDED_STATE_UNDEFINED if status.mode is None
                       else px4.LANDED_STATE[status.mode])
        if self._due("home"):
            for link in self._links:
                self._home(link)
        if self._due("gps"):
            lat, lon, alt = self.geo.to_global(*self._arena_xyz())
            self._each("gps_raw_int_send", int(self.sim.time * 1e6), 3, int(lat * 1e7),
                       int(lon * 1e7), int(alt * 1000), 80, 120, 0, 0, 12)
        stamp = self.sim.uav_estimate(self.robot)[0]
        if stamp != self._estimate_sent:  # every state estimate (60 Hz), so that a camera
            self._estimate_sent = stamp  # frame's tick has the exact attitude it was taken at
            self._position()

    def _position(self) -> None:
        odo = self.uav.odometry()
        imu = self.uav.imu()
        p, t = odo.pose, odo.twist
        ms = int(round(odo.stamp * 1000))
        n, e, d = self._to_ned(p.x, p.y, p.z)
        vn, ve, vd = conv.enu_to_ned(t.vx, t.vy, t.vz)
        roll, pitch, yaw = conv.euler_enu_to_ned(p.roll, p.pitch, p.yaw)
        rates = conv.flu_to_frd(*self.sim.quads[self.robot].rates)
        lat, lon, alt = self.geo.to_global(p.x, p.y, p.z)
        self._each("local_position_ned_send", ms, n, e, d, vn, ve, vd)
        self._each("attitude_send", ms, roll, pitch, yaw, *rates)
        self._each("global_position_int_send", ms, int(lat * 1e7), int(lon * 1e7),
                   int(alt * 1000), int((p.z - self.home[2]) * 1000), int(vn * 100),
                   int(ve * 100), int(vd * 100), int(math.degrees(yaw) % 360 * 100))
        acc = conv.flu_to_frd(*imu.linear_acceleration)
        gyro = conv.flu_to_frd(*imu.angular_velocity)
        self._each("highres_imu_send", int(odo.stamp * 1e6), *acc, *gyro, 0.0, 0.0, 0.0,
                   1013.25, 0.0, alt, 20.0, 0b111111)

