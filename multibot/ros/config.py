"""Settings of the ``ros2`` robot backend: topic names, namespaces, QoS, frames, the MAVLink
connection and the watchdog. The defaults are the contract (shared/CONTRACT.md, "Robots beyond
the built-in simulator"), i.e. what ``multibot sim --serve ros2,mavlink`` offers; a user points
them at their own robots with the ``robots: {ros2: ...}`` section of the configuration file
(README, "Your own robots").

A fleet (``--fleet uav=2,ugv=2``, or a world file's robots) derives each robot's settings from
its name: ``ugv`` and ``uav`` are ``ugv:`` and ``uav:`` as given; ``ugvN`` is ``ugv:`` in the
namespace ``/ugvN``; ``uavN`` is ``uav:`` as PX4 SITL's instance N - 1 (MAVLink port + N - 1,
system id + N - 1) with its camera under ``/uavN/...``. ``robots: {ugv2: {...}, uav1: {...}}``
overrides any field of one robot.

QoS by kind (STYLE.md §15): commands and state (``cmd_vel``, ``odom``, ``/clock``) are reliable;
``scan`` is ``sensor_data`` (best effort, keep last 5); images are reliable, keep last 1
(measured here: best effort lost 13-38 % of 640x480 frames on loopback). A reliable subscriber
never connects to a best-effort publisher, so set ``qos`` to match what the robot publishes.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path
from typing import Annotated, Any, Literal

import pydantic
from pydantic import BaseModel, ConfigDict, Field, StringConstraints

from multibot.core.config import load_config
from multibot.domain.errors import ConfigError
from multibot.domain.fleet import check_robot_name, robot_number, robot_type
from multibot.robots.camera import DOWNWARD_ROTATION, FRONT_ROTATION

QosName = Literal["reliable", "sensor_data"]
# ROS 2 names (topics relative or absolute; namespaces absolute), checked here so that a typo is a
# one-line configuration error, not an exception from rclpy
_NAME = r"[A-Za-z][A-Za-z0-9_]*"
TopicName = Annotated[str, StringConstraints(pattern=rf"^/?{_NAME}(/{_NAME})*$")]
Namespace = Annotated[str, StringConstraints(pattern=r"^(/[A-Za-z][A-Za-z0-9_]*)+/?$|^/$")]
MavlinkUrl = Annotated[str, StringConstraints(
    pattern=r"^(udpin|udpout|udp|tcp|tcpin):[A-Za-z0-9.\-]+:\d{1,5}$|^/dev/[A-Za-z0-9_/.\-]+(,\d+)?$")]

# the simulator's cameras' mountings (multibot/robots/camera.py): looking down, looking ahead
DOWNWARD = tuple(float(v) for v in DOWNWARD_ROTATION)
FORWARD = tuple(float(v) for v in FRONT_ROTATION)


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class CameraSettings(_Strict):
    image: TopicName  # sensor_msgs/Image topic
    info: TopicName  # sensor_msgs/CameraInfo topic
    # camera-to-body rotation (row-major 3x3, camera axes x right, y down, z optical) and offset
    # [m]: the mounting a URDF / TF would give (no tf2 wheels exist for pip installs)
    rotation_body: tuple[float, float, float, float, float, float, float, float, float]
    offset_body: tuple[float, float, float] = (0.0, 0.0, 0.0)
    qos: QosName = "reliable"
    idle_unsubscribe: float = Field(default=2.0, gt=0)  # [s wall] drop the stream when unread


class UgvSettings(_Strict):
    namespace: Namespace = "/ugv"
    cmd_vel: TopicName = "cmd_vel"
    odom: TopicName = "odom"
    scan: TopicName = "scan"
    bumper: TopicName | None = "bumper"  # std_msgs/Bool contact; None if the robot has none
    camera: CameraSettings | None = CameraSettings(
        image="camera/image_raw", info="camera/camera_info", rotation_body=FORWARD,
        offset_body=(0.2, 0.0, 0.3))
    scan_qos: QosName = "sensor_data"
    # where the odometry frame's origin lies in the arena frame (x [m], y [m], yaw [rad]):
    # (0, 0, 0) for the simulator, the robot's start pose for a robot whose odom starts at zero
    odom_origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    # a TurtleBot 4 / Create 3 accepts up to ~0.3 m/s; the robot layer's limits apply below this
    speed_max: float = Field(default=1.5, gt=0)  # [m/s]

    def topic(self, name: str) -> str:
        return name if name.startswith("/") else f"{self.namespace.rstrip('/')}/{name}"


class UavSettings(_Strict):
    # pymavlink connection string: listen where PX4 SITL sends its offboard-API stream
    mavlink_url: MavlinkUrl = "udpin:127.0.0.1:14540"
    system_id: int = Field(default=1, ge=1, le=255)  # the vehicle's MAVLink system id
    source_system: int = Field(default=255, ge=1, le=255)  # ours, as a ground station
    # where PX4's local NED origin lies in the arena frame (x east [m], y north [m])
    local_origin: tuple[float, float] = (0.0, 0.0)
    setpoint_period: float = Field(default=0.1, gt=0, le=0.4)  # [s clock] re-send (>= 2.5 Hz)
    ack_timeout: float = Field(default=1.0, gt=0)  # [s wall] for COMMAND_ACK
    camera: CameraSettings | None = CameraSettings(
        image="/uav/camera/image_raw", info="/uav/camera/camera_info", rotation_body=DOWNWARD)


class Ros2Settings(_Strict):
    """``robots: {ros2: ...}`` in the configuration file."""

    ugv: UgvSettings = UgvSettings()
    uav: UavSettings = UavSettings()
    use_sim_time: bool = True  # follow /clock (a simulator); False: the host's clock (hardware)
    clock_topic: TopicName = "/clock"
    watchdog: float = Field(default=0.6, gt=0, le=5.0)  # [s wall] silence that means "lost"
    connect_timeout: float = Field(default=15.0, gt=0)  # [s wall] to find the robots at start
    node_name: Annotated[str, StringConstraints(pattern=r"^[A-Za-z][A-Za-z0-9_]*$")] = \
        "multibot_robots"
    # per-robot overrides by name, over what the name derives (module docstring)
    robots: dict[str, dict[str, Any]] = {}

    @pydantic.field_validator("robots")
    @classmethod
    def _known_robots(cls, robots: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
        for name in robots:
            try:
                check_robot_name(name)
            except ConfigError as exc:
                raise ValueError(str(exc)) from None
        return robots

    def robot(self, name: str) -> UgvSettings | UavSettings:
        """The settings of robot ``name`` (``ugv``, ``ugv2``, ``uav1``, ...)."""
        kind, number = robot_type(name), robot_number(name)
        if kind == "ugv":
            base: UgvSettings | UavSettings = self.ugv if number is None else \
                self.ugv.model_copy(update={"namespace": f"/{name}"})
        elif kind == "uav":
            base = self.uav if number is None else _uav_instance(self.uav, name, number - 1)
        else:
            raise ConfigError(f"robots.ros2: {name!r} is not a UAV or UGV name")
        override = self.robots.get(name)
        if not override:
            return base
        try:
            return type(base).model_validate({**base.model_dump(), **override})
        except pydantic.ValidationError as exc:
            raise ConfigError(_why(exc, f"robots.ros2.robots.{name}")) from None

    def fleet(self, names: Iterable[str]) -> dict[str, UgvSettings | UavSettings]:
        """The settings of each robot of a fleet, by name."""
        return {name: self.robot(name) for name in names}

    @classmethod
    def load(cls, path: str | Path | None = None) -> Ros2Settings:
        """The ``robots.ros2`` section of the configuration (``path``, else the file that
        multibot/core/config.py finds), or the defaults."""
        section = load_config(path).robots.get("ros2", {})
        try:
            settings = cls.model_validate(section)
        except pydantic.ValidationError as exc:
            raise ConfigError(_why(exc, "robots.ros2")) from None
        settings.fleet(settings.robots)  # every override checked now, not mid-mission
        return settings


def _why(exc: pydantic.ValidationError, where: str) -> str:
    return "; ".join(f"{where}.{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in exc.errors())


_PORT = re.compile(r"^(.*:)(\d{1,5})$")


def _uav_instance(uav: UavSettings, name: str, instance: int) -> UavSettings:
    """``uav`` as PX4 SITL's vehicle ``instance`` (0-based): its offboard port and system id
    counted on from the first one's, its camera topics under ``/<name>/`` instead of ``/uav/``.
    A serial URL stays as it is (one per robot: set it under ``robots``)."""
    update: dict[str, Any] = {"system_id": min(255, uav.system_id + instance)}
    m = _PORT.match(uav.mavlink_url)
    if m and not uav.mavlink_url.startswith("/dev/"):
        update["mavlink_url"] = f"{m.group(1)}{int(m.group(2)) + instance}"
    if uav.camera is not None:
        def move(topic: str) -> str:
            return f"/{name}/{topic[5:]}" if topic.startswith("/uav/") else topic

        update["camera"] = uav.camera.model_copy(
            update={"image": move(uav.camera.image), "info": move(uav.camera.info)})
    return uav.model_copy(update=update)
