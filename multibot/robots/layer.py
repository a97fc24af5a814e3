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

from multibot.core.competency import CompetencyLibrary
from multibot.core.landmarks import LandmarkLibrary
from multibot.robots.control.limits import SafetyLimits
from multibot.robots.control.uav import UavConfig, UavPilot
from multibot.robots.control.ugv import UgvConfig, UgvNavigator
from multibot.robots.interface import RobotTeam
from multibot.robots.missions.detection import DetectionWorker


class Preempted(Exception):  # noqa: N818  (a control-flow signal, not an error)
    """The running task was pre-empted by ``stop``/``hold``/``land``."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


@dataclass(frozen=True)
class Event:
    """Something an operator interface may show: a Table 1 message, progress, a path."""

    kind: str  # "plan", "task", "message", "result", "landmark", "path", "done", "stop"
    message: str = ""
    robot: str | None = None
    task: str | None = None
    data: dict[str, Any] = field(default_factory=dict)


class Detector(Protocol):
    def detect(self, image: Any) -> list[Any]: ...


@dataclass(frozen=True)
class LayerConfig:
    dt: float = 0.05  # [s] control period (20 Hz)
    search_altitude: float | None = None  # [m] None: from the camera and detector
    sync_detection: bool = True  # wait for each frame's detections (deterministic, headless)
    ugv: UgvConfig = field(default_factory=UgvConfig)
    uav: UavConfig = field(default_factory=UavConfig)


class RobotLayer:
    """Shared state and control beat of the task handlers."""

    def __init__(self, team: RobotTeam, library: CompetencyLibrary, landmarks: LandmarkLibrary,
                 *, detector: Detector | None = None, config: LayerConfig | None = None,
                 emit: Callable[[Event], None] | None = None,
                 pixel_to_floor: Callable[..., tuple[float, float]] | None = None) -> None:
        self.team = team
        self.clock = team.clock
        self.library = library
        self.landmarks = landmarks
        self.limits = SafetyLimits.from_library(library)
        cfg = config or LayerConfig()
        lim = self.limits
        follower = replace(cfg.ugv.follower, speed_max=min(cfg.ugv.follower.speed_max,
                                                           lim.ugv_speed_max),
                           yaw_rate_max=min(cfg.ugv.follower.yaw_rate_max, lim.ugv_yaw_rate_max))
        ugv_cfg = replace(cfg.ugv, follower=follower, arena_half=library.arena.size / 2)
        uav_cfg = replace(cfg.uav, speed_max=min(cfg.uav.speed_max, lim.uav_speed_max),
                          climb_max=min(cfg.uav.climb_max, lim.uav_climb_max))
        self.config = replace(cfg, ugv=ugv_cfg, uav=uav_cfg)
        self.ugv = UgvNavigator(team.ugv, ugv_cfg)
        self.uav = UavPilot(team.uav, uav_cfg)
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
    def emit(self, kind: str, message: str = "", **data: Any) -> None:
        if self._emit is not None:
            self._emit(Event(kind, message, data.pop("robot", None), data.pop("task", None), data))

    def say(self, message: str, **data: Any) -> None:
        """An operator-facing message (paper Table 1)."""
        self.emit("message", message, **data)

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
                from multibot.robots.perception.geometry import pixel_to_floor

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

    # ------------------------------------------------------------------ flying
    def ensure_flying(self, deadline: float, altitude: float | None = None,
                      clear_height: float | None = None) -> None:
        """A UAV asked to fly while landed takes off by itself (shared/CONTRACT.md).

        Returns once it is flying at ``altitude``, or, with ``clear_height`` [m], as soon as it
        has climbed that high (the caller's set-points then carry the climb on)."""
        if self.uav.flying():
            return
        from multibot.robots.control.state import NavState
        from multibot.robots.missions.base import run_until

        alt = altitude if altitude is not None else self.config.uav.default_altitude
        self.limits.check_altitude(alt)
        self.say(f"The UAV is on the ground; taking off to {alt:.1f} m first.", robot="uav")
        with self.control():
            self.uav.begin_takeoff(alt)

        def step() -> NavState:
            if clear_height is not None and self.uav.odometry().pose.z >= clear_height:
                return NavState.ARRIVED
            return self.uav.step_takeoff()

        run_until(self, step, deadline, "take-off")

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

