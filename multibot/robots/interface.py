"""The seam between the robot layer and whatever moves the robots (simulator, ROS, MAVLink).

Commands go in, sensor messages come out: the same messages a real robot's driver publishes.
The robot layer sees only these types, so it cannot tell the built-in simulator from hardware,
and an adapter in another process can sit behind the same seam (STYLE.md §2, §6).

Frames: arena frame, metres, origin at the arena's centre, x east, y north, z up; yaw [rad]
counter-clockwise from +x. Body frame: x forward, y left, z up. Times are seconds on ``Clock``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

import numpy as np


# --------------------------------------------------------------------------- messages
@dataclass(frozen=True, slots=True)
class Pose:
    x: float  # [m]
    y: float  # [m]
    z: float = 0.0  # [m]
    roll: float = 0.0  # [rad]
    pitch: float = 0.0  # [rad]
    yaw: float = 0.0  # [rad]


@dataclass(frozen=True, slots=True)
class Twist:
    """Velocity: linear in the arena frame for the UAV, in the body frame for the UGV."""

    vx: float = 0.0  # [m/s]
    vy: float = 0.0  # [m/s]
    vz: float = 0.0  # [m/s]
    wz: float = 0.0  # [rad/s]


@dataclass(frozen=True, slots=True)
class Odometry:
    """A pose estimate: the UAV's state estimate, or the UGV's wheel odometry (which drifts)."""

    stamp: float  # [s]
    pose: Pose
    twist: Twist


@dataclass(frozen=True, slots=True)
class Imu:
    stamp: float  # [s]
    angular_velocity: tuple[float, float, float]  # [rad/s] body frame
    linear_acceleration: tuple[float, float, float]  # [m/s^2] body frame, gravity included


@dataclass(frozen=True, slots=True)
class LaserScan:
    """A planar scan in the sensor (= body) frame; beam i is at angle_min + i * angle_increment."""

    stamp: float  # [s]
    angle_min: float  # [rad]
    angle_increment: float  # [rad]
    range_min: float  # [m]
    range_max: float  # [m]
    # [m] float32, shape (n,); range_max + 1 or inf where nothing was hit
    ranges: np.ndarray


@dataclass(frozen=True, slots=True)
class CameraInfo:
    """Pinhole intrinsics and where the camera sits on the body."""

    width: int  # [px]
    height: int  # [px]
    fx: float  # [px]
    fy: float  # [px]
    cx: float  # [px]
    cy: float  # [px]
    # camera-to-body rotation (3x3, row-major) and offset [m]; camera axes: x right, y down,
    # z along the optical axis (OpenCV convention)
    rotation_body: tuple[float, ...] = (1, 0, 0, 0, 1, 0, 0, 0, 1)
    offset_body: tuple[float, float, float] = (0.0, 0.0, 0.0)


class CameraImage:
    """A camera frame: ``stamp`` [s], ``image`` uint8 (h, w, 3) BGR as OpenCV, ``info``, and
    ``pose``, the robot's estimated pose when the frame was taken. ``grey`` is its luma (h, w)
    (``cv2.COLOR_BGR2GRAY``), what the digit detector reads.

    A frame made from BGR (``CameraImage(stamp, image, info, pose)``, a real camera) computes
    ``grey`` when first read; one made from grey (``CameraImage.from_grey``, the simulator)
    computes ``image`` only when first read, with the producer's ``colour`` function (grey ->
    BGR), so that readers of grey alone never pay for colour. Each is kept once computed, and is
    read-only when the frame's source is. Immutable."""

    __slots__ = ("stamp", "info", "pose", "_image", "_grey", "_colour")
    stamp: float
    info: CameraInfo
    pose: Pose
    _image: np.ndarray | None
    _grey: np.ndarray | None
    _colour: Callable[[np.ndarray], np.ndarray] | None

    def __init__(self, stamp: float, image: np.ndarray, info: CameraInfo, pose: Pose) -> None:
        self._set(stamp, info, pose, image, None, None)

    @classmethod
    def from_grey(cls, stamp: float, grey: np.ndarray, info: CameraInfo, pose: Pose,
                  colour: Callable[[np.ndarray], np.ndarray] | None = None) -> CameraImage:
        """A frame from its grey image (h, w); ``colour`` makes the BGR one from it (default:
        the grey in all three channels)."""
        frame = cls.__new__(cls)
        frame._set(stamp, info, pose, None, grey, colour)
        return frame

    def _set(self, stamp: float, info: CameraInfo, pose: Pose, image: np.ndarray | None,
             grey: np.ndarray | None, colour: Callable[[np.ndarray], np.ndarray] | None
             ) -> None:
        for name, value in (("stamp", stamp), ("info", info), ("pose", pose), ("_image", image),
                            ("_grey", grey), ("_colour", colour)):
            object.__setattr__(self, name, value)

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"CameraImage is immutable (cannot set {name!r})")

    @property
    def image(self) -> np.ndarray:
        image = self._image
        if image is None:
            import cv2

            grey = self._grey
            assert grey is not None
            image = (self._colour(grey) if self._colour is not None
                     else cv2.cvtColor(grey, cv2.COLOR_GRAY2BGR))
            image.setflags(write=grey.flags.writeable)
            object.__setattr__(self, "_image", image)
        return image

    @property
    def grey(self) -> np.ndarray:
        grey = self._grey
        if grey is None:
            import cv2

            image = self._image
            assert image is not None
            grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
            grey.setflags(write=image.flags.writeable)
            object.__setattr__(self, "_grey", grey)
        return grey

    def __repr__(self) -> str:
        pixels = self._image if self._image is not None else self._grey
        shape = None if pixels is None else pixels.shape
        return f"CameraImage(stamp={self.stamp!r}, {shape}, info={self.info!r}, pose={self.pose!r})"


class FlightMode(StrEnum):
    LANDED = "landed"
    TAKING_OFF = "taking_off"
    FLYING = "flying"
    LANDING = "landing"


@dataclass(frozen=True, slots=True)
class RobotStatus:
    stamp: float  # [s]
    armed: bool = True
    mode: FlightMode | None = None  # UAV only
    battery: float = 1.0  # fraction of full
    collision: bool = False  # UGV: touching an obstacle or a wall now
    collisions: int = 0  # collision events since start
    extra: dict[str, float] = field(default_factory=dict)


# --------------------------------------------------------------------------- drivers
class Clock(ABC):
    """Time of the robot world. The simulator's clock advances the world when slept on."""

    @abstractmethod
    def now(self) -> float:
        """Current time [s]."""

    @abstractmethod
    def sleep(self, duration: float) -> None:
        """Let ``duration`` seconds pass (simulated or real)."""

    def enter_branch(self) -> None:  # noqa: B027  (real time needs nothing: a no-op default)
        """A thread more drives robots on this clock (a parallel branch of a plan): a simulated
        clock then lets time pass only once every branch sleeps. Call before starting the
        thread; the thread calls :meth:`leave_branch` when done."""

    def leave_branch(self) -> None:  # noqa: B027
        """The branch of the calling thread is done (see :meth:`enter_branch`)."""

    def wait_turn(self) -> None:  # noqa: B027
        """A new branch's first call: a simulated clock lets it run once no other branch does,
        in a fixed order, so that parallel runs repeat exactly. Real time: nothing to do."""


class UavDriver(ABC):
    """Basic control of a quadrotor, as PX4 offers it (offboard setpoints)."""

    name: str = "uav"

    @abstractmethod
    def arm(self) -> None: ...

    @abstractmethod
    def disarm(self) -> None: ...

    @abstractmethod
    def takeoff(self, altitude: float) -> None:
        """Climb vertically to ``altitude`` [m] and hold. Returns at once."""

    @abstractmethod
    def land(self) -> None:
        """Descend and disarm on touchdown. Returns at once."""

    @abstractmethod
    def set_position(self, x: float, y: float, z: float, yaw: float | None = None) -> None:
        """Position setpoint in the arena frame [m], [rad]; ``None`` keeps the heading."""

    @abstractmethod
    def set_velocity(self, vx: float, vy: float, vz: float, yaw_rate: float = 0.0) -> None:
        """Velocity setpoint in the arena frame [m/s], [rad/s]."""

    @abstractmethod
    def hold(self) -> None:
        """Hold the current position (brake)."""

    @abstractmethod
    def odometry(self) -> Odometry: ...

    @abstractmethod
    def imu(self) -> Imu: ...

    @abstractmethod
    def status(self) -> RobotStatus: ...

    @abstractmethod
    def camera(self) -> CameraImage | None:
        """The latest downward camera frame, or None before the first."""


class UgvDriver(ABC):
    """Basic control of a differential-drive ground vehicle."""

    name: str = "ugv"

    @abstractmethod
    def cmd_vel(self, linear: float, angular: float) -> None:
        """Body-frame velocity command [m/s], [rad/s]; held until the next one."""

    @abstractmethod
    def stop(self) -> None: ...

    @abstractmethod
    def odometry(self) -> Odometry:
        """Wheel odometry: starts at the true start pose, drifts with distance."""

    @abstractmethod
    def scan(self) -> LaserScan | None:
        """The latest LiDAR scan, or None before the first."""

    @abstractmethod
    def status(self) -> RobotStatus: ...

    @abstractmethod
    def camera(self) -> CameraImage | None:
        """The latest front camera frame, or None before the first."""


Driver = UavDriver | UgvDriver


class RobotTeam:
    """What a backend hands the robot layer: a clock and a driver per robot name.

    Names are the competency library's (``uav``, ``ugv``, or ``uav1``, ``uav2``, ``ugv1`` for
    larger teams); each driver's ``name`` is its key here.
    """

    def __init__(self, clock: Clock, robots: dict[str, Driver]) -> None:
        for name, driver in robots.items():
            if not isinstance(driver, UavDriver | UgvDriver):
                raise TypeError(f"robot {name!r}: {type(driver).__name__} is not a driver")
            driver.name = name
        self.clock = clock
        self.robots = dict(robots)

    def uavs(self) -> dict[str, UavDriver]:
        return {n: d for n, d in self.robots.items() if isinstance(d, UavDriver)}

    def ugvs(self) -> dict[str, UgvDriver]:
        return {n: d for n, d in self.robots.items() if isinstance(d, UgvDriver)}

    @property
    def uav(self) -> UavDriver:
        """The team's only UAV (``LookupError`` when it has none or several)."""
        return _only(self.uavs(), "UAV")

    @property
    def ugv(self) -> UgvDriver:
        """The team's only UGV (``LookupError`` when it has none or several)."""
        return _only(self.ugvs(), "UGV")

    def __repr__(self) -> str:
        return f"RobotTeam({', '.join(self.robots)})"


def _only(drivers: dict[str, Any], kind: str) -> Any:
    if len(drivers) != 1:
        names = ", ".join(drivers) or "none"
        raise LookupError(f"the team has {len(drivers)} {kind}s ({names}), not exactly one")
    return next(iter(drivers.values()))


# --------------------------------------------------------------------------- backends
class RobotBackend(ABC):
    """Robots opened for a site: what ``multibot.app.robots.open_robots`` returns.

    ``team`` is the seam the robot layer drives; ``truth`` is the simulator's ground truth (for
    an optional overlay and benchmarks), ``None`` for real robots.
    """

    team: RobotTeam

    @abstractmethod
    def truth(self) -> dict[str, Pose] | None:
        """True poses by robot name, or None where nobody knows them (real robots)."""

    @abstractmethod
    def start(self, realtime_factor: float | None = None) -> None:
        """Let the robots' world run on its own (the simulator's background thread)."""

    @abstractmethod
    def close(self) -> None:
        """Stop and release the robots (connections, threads)."""

    def __enter__(self) -> RobotBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
