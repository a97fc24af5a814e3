"""The Layer of Robot Control (paper §2.2.2, Figure 6): one object that holds what the task
handlers share -- the team on the seam, the safety limits, the UGV's navigator (SLAM + Theta*-APF),
the UAV's pilot, the shared landmark library, the digit detector -- and the control loop's beat.

The loop runs on the seam only: read sensors, command, ``clock.sleep(dt)``. Commands are issued
under ``lock`` after a pre-emption check, so :meth:`preempt` (from any thread) halts the robots at
once and no later command of the running task gets through.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import SafetyError
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.site import Site
from multibot.robots.control.limits import SafetyLimits
from multibot.robots.control.uav import UavConfig, UavPilot
from multibot.robots.control.ugv import UgvConfig, UgvNavigator
from multibot.robots.events import MissionEvent, Note
from multibot.robots.interface import FlightMode, RobotTeam, UavDriver
from multibot.robots.perception.worker import DetectionWorker


class Preempted(Exception):  # noqa: N818  (a control-flow signal, not an error)
    """The running task was pre-empted by ``stop``/``hold``/``land``."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class Detector(Protocol):
    def detect(self, image: Any) -> list[Any]: ...


@dataclass(frozen=True)
class LayerConfig:
    dt: float = 0.05  # [s] control period (20 Hz)
    sync_detection: bool = True  # wait for each frame's detections (deterministic, headless)
    ugv: UgvConfig = field(default_factory=UgvConfig)
    uav: UavConfig = field(default_factory=UavConfig)


class RobotLayer:
    """Shared state and control beat of the task handlers."""

    def __init__(self, team: RobotTeam, library: CompetencyLibrary, landmarks: LandmarkLibrary,
                 *, detector: Detector | None = None, config: LayerConfig | None = None,
                 emit: Callable[[MissionEvent], None] | None = None,
                 pixel_to_floor: Callable[..., tuple[float, float]] | None = None,
                 site: Site | None = None) -> None:
        self.team = team
        self.clock = team.clock
        self.library = library
        self.landmarks = landmarks
        self.site = site or Site()  # where the robots are: geofence, map and planner extent
        self.limits = SafetyLimits.from_library(library, self.site)
        cfg = config or LayerConfig()
        lim = self.limits
        follower = replace(cfg.ugv.follower, speed_max=min(cfg.ugv.follower.speed_max,
                                                           lim.ugv_speed_max),
                           yaw_rate_max=min(cfg.ugv.follower.yaw_rate_max, lim.ugv_yaw_rate_max))
        ugv_cfg = replace(cfg.ugv, follower=follower, arena_half=self.site.half,
                          slam=cfg.ugv.slam.for_arena(self.site.half))
        uav_cfg = replace(cfg.uav, speed_max=min(cfg.uav.speed_max, lim.uav_speed_max),
                          climb_max=min(cfg.uav.climb_max, lim.uav_climb_max))
        self.config = replace(cfg, ugv=ugv_cfg, uav=uav_cfg)
        self.ugv = UgvNavigator(team.ugv, ugv_cfg, self.limits)
        self.uav = UavPilot(team.uav, uav_cfg, self.limits)
        # where each robot started (its own estimate): the home of ``returnToStart``
        u = self.uav.odometry().pose
        self.start: dict[str, tuple[float, float]] = {"uav": (u.x, u.y),
                                                      "ugv": (self.ugv.pose.x, self.ugv.pose.y)}
        self._detector = detector
        self._pixel_to_floor = pixel_to_floor
        self._emit = emit
        self.lock = threading.RLock()
        self._preempt: str | None = None
        self._worker: DetectionWorker | None = None

    # ------------------------------------------------------------------ events
    def emit(self, event: MissionEvent) -> None:
        """Tell the operator interfaces (multibot/robots/events.py)."""
        if self._emit is not None:
            self._emit(event)

    def say(self, message: str, robot: str | None = None, task: str | None = None) -> None:
        """An operator-facing message (paper Table 1)."""
        self.emit(Note(message=message, robot=robot, task=task))

    # ------------------------------------------------------------------ detector
    @property
    def detector(self) -> Detector:
        if self._detector is None:
            try:
                from multibot.robots.perception import DigitDetector
            except ImportError:
                from multibot.robots.perception.detector import DigitDetector

            self._detector = DigitDetector()
        return self._detector

    def pixel_to_floor(self, u: float, v: float, info: Any, pose: Any) -> tuple[float, float]:
        """Pixel + camera pose -> floor point [m] (PERCEPTION's model unless injected)."""
        if self._pixel_to_floor is None:
            try:
                from multibot.robots.perception import pixel_to_floor
            except ImportError:
                from multibot.robots.camera import pixel_to_floor

            self._pixel_to_floor = pixel_to_floor
        return self._pixel_to_floor(u, v, info, pose)

    def detection_worker(self) -> DetectionWorker:
        """The thread that runs the detector on camera frames (started on first use)."""
        with self.lock:
            if self._worker is None:
                self._worker = DetectionWorker(self.detector)
            return self._worker

    def close(self) -> None:
        if self._worker is not None:
            self._worker.close()
            self._worker = None

    # ------------------------------------------------------------------ manual control
    def drive(self, robot: str, vx: float = 0.0, vy: float = 0.0, vz: float = 0.0,
              wz: float = 0.0) -> tuple[float, float, float, float]:
        """A velocity command from an operator's sticks, within the safety limits (UAV: arena
        frame vx, vy, vz [m/s], yaw rate wz [rad/s]; UGV: forward vx, turn wz). Returns what
        was sent; all zero stops a UGV and holds a UAV."""
        with self.lock:
            driver = self.team.robots[robot]
            odom = driver.odometry()  # the predictive fence works on the robot's own estimate
            measured = (odom.twist.vx, odom.twist.vy, odom.twist.vz)
            if isinstance(driver, UavDriver):
                vx, vy, vz, wz = self.limits.limit_velocity("uav", odom.pose, vx, vy, vz, wz,
                                                            measured=measured)
                driver.set_velocity(vx, vy, vz, wz)
            else:
                vx, vy, vz, wz = self.limits.limit_velocity("ugv", odom.pose, vx, wz=wz,
                                                            measured=measured)
                if vx == 0.0 and wz == 0.0:
                    driver.stop()
                else:
                    driver.cmd_vel(vx, wz)
        return vx, vy, vz, wz

    def halt_robot(self, robot: str) -> None:
        """Stop one robot now: a UGV halts, a UAV holds where it is."""
        with self.lock:
            driver = self.team.robots[robot]
            if isinstance(driver, UavDriver):
                driver.hold()
            else:
                driver.stop()

    def takeoff_now(self, altitude: float) -> None:
        """Arm if landed and climb to ``altitude`` [m] (within the altitude limits); in the air
        already, refused: a take-off never sends a flying UAV down to its altitude."""
        self.limits.check_altitude(altitude)
        with self.lock:
            uav = self.team.uav
            mode = uav.status().mode
            if mode in (FlightMode.FLYING, FlightMode.TAKING_OFF):
                raise SafetyError(f"the UAV is already in the air "
                                  f"({uav.odometry().pose.z:.1f} m)")
            if mode in (FlightMode.LANDED, None):
                uav.arm()
            uav.takeoff(altitude)

    def land_now(self) -> None:
        with self.lock:
            self.team.uav.land()

    # ------------------------------------------------------------------ beat
    def now(self) -> float:
        return self.clock.now()

    @contextmanager
    def control(self) -> Iterator[None]:
        """One control step: under the lock, refuse to go on if pre-empted, update the sensors."""
        with self.lock:
            if self._preempt is not None:
                raise Preempted(self._preempt)
            self.ugv.update()
            yield

    def sleep(self, duration: float | None = None) -> None:
        """Let one control period (or ``duration``) pass on the robots' clock."""
        self.clock.sleep(self.config.dt if duration is None else duration)

    # ------------------------------------------------------------------ pre-emption
    @property
    def preempted(self) -> str | None:
        return self._preempt

    def preempt(self, reason: str, action: str = "stop") -> None:
        """Halt the robots now (any thread); the running task ends as pre-empted.
        ``action``: ``stop``/``hold`` (UGV stops, UAV holds) or ``land`` (UAV lands)."""
        with self.lock:
            self._preempt = reason
            self.halt(action)

    def halt(self, action: str = "stop") -> None:
        with self.lock:
            self.ugv.halt()
            if action == "land":
                self.uav.land()
            elif not self.uav.landed():
                self.uav.hold()

    def clear_preempt(self) -> None:
        with self.lock:
            self._preempt = None

