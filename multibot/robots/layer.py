"""The Layer of Robot Control (paper §2.2.2, Figure 6): one object that holds what the task
handlers share -- the team on the seam, the safety limits, the UGV's navigator (SLAM + Theta*-APF),
the UAV's pilot, the shared landmark library, the digit detector -- and the control loop's beat.

The loop runs on the seam only: read sensors, command, ``clock.sleep(dt)``. Commands are issued
under ``lock`` after a pre-emption check, so :meth:`preempt` (from any thread) halts the robots at
once and no later command of the running task gets through.

A fleet: one pilot per UAV (``pilots``), one navigator per UGV (``navigators``), by robot name;
``uav`` / ``ugv`` are the only ones of a fleet of one UAV and one UGV. Tasks of parallel branches
run in their own threads and take turns on ``lock`` step by step; ``control(name, ...)`` checks
the pre-emption of the whole layer and of each robot it names (``preempt(..., robot=...)`` stops
one robot), and updates the named UGVs' maps, plus those of the UGVs no task drives (``busy``).
UAVs of a fleet fly at their own altitude layer (``altitude_for``), so that two never meet.
"""

from __future__ import annotations

import math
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
from multibot.robots.interface import FlightMode, Pose, RobotTeam, UavDriver
from multibot.robots.perception.worker import DetectionWorker


class Preempted(Exception):  # noqa: N818  (a control-flow signal, not an error)
    """The running task was pre-empted by ``stop``/``hold``/``land``."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


UAV_LAYER = 1.5  # [m] altitude between the layers of two UAVs of a fleet
SEPARATION = (2.5, 1.0)  # [m] horizontal, vertical: closer than both, two UAVs are in conflict
STEP_ASIDE = 1.0  # [m/s] the speed at which the second UAV of a conflict gives way
LOOKAHEAD = 1.5  # [s] of closing speed added to the horizontal separation (braking room)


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
        self.navigators = {n: UgvNavigator(d, ugv_cfg, self.limits) for n, d in team.ugvs().items()}
        self.pilots = {n: UavPilot(d, uav_cfg, self.limits) for n, d in team.uavs().items()}
        # UAV k of a fleet of several: its layer, k * UAV_LAYER away from the others
        self.layers = {n: (k * UAV_LAYER if len(self.pilots) > 1 else 0.0)
                       for k, n in enumerate(self.pilots)}
        if len(self.pilots) > 1:
            for name, pilot in self.pilots.items():
                pilot.separation = self._separation(name)
        self.busy: set[str] = set()  # robots a running task drives (guarded by ``lock``)
        self.found: dict[int, str] = {}  # digits found in the running plan, by which UAV
        self.searching: dict[int, set[str]] = {}  # UAVs searching for each digit now
        self._preempt_robots: dict[str, str] = {}
        # where each robot started (its own estimate): the home of ``returnToStart``
        self.start: dict[str, tuple[float, float]] = {
            n: (p.odometry().pose.x, p.odometry().pose.y) for n, p in self.pilots.items()}
        self.start.update({n: (nav.pose.x, nav.pose.y) for n, nav in self.navigators.items()})
        self._detector = detector
        self._pixel_to_floor = pixel_to_floor
        self._emit = emit
        self.lock = threading.RLock()
        self._preempt: str | None = None
        self._worker: DetectionWorker | None = None

    # ------------------------------------------------------------------ robots
    @property
    def uav(self) -> UavPilot:
        """The pilot of the only UAV (``LookupError`` in a fleet of several)."""
        return _only(self.pilots, "UAV")

    @property
    def ugv(self) -> UgvNavigator:
        """The navigator of the only UGV (``LookupError`` in a fleet of several)."""
        return _only(self.navigators, "UGV")

    def pilot(self, name: str) -> UavPilot:
        try:
            return self.pilots[name]
        except KeyError:
            raise LookupError(f"no UAV named {name!r}; the UAVs are "
                              f"{', '.join(self.pilots)}") from None

    def navigator(self, name: str) -> UgvNavigator:
        try:
            return self.navigators[name]
        except KeyError:
            raise LookupError(f"no UGV named {name!r}; the UGVs are "
                              f"{', '.join(self.navigators)}") from None

    def altitude_for(self, name: str, altitude: float, high: bool = False) -> float:
        """``altitude`` [m] moved to UAV ``name``'s layer: up from a low default, down from a
        ``high`` one (the search altitude), within the limits."""
        shift = self.layers.get(name, 0.0)
        z = altitude - shift if high else altitude + shift
        return max(self.limits.altitude_min, min(self.limits.altitude_max - 0.5, z)) \
            if shift else altitude

    def _separation(self, name: str) -> Callable[[Pose, float, float], tuple[float, float]]:
        """UAV ``name``'s separation rule: within ``SEPARATION`` of another UAV in the air (off
        their layers: climbing, or told the same altitude), the first of the two in the fleet
        may only move away from the other, the second steps aside, away from the first (from a
        UAV hovering idle, nobody steps aside: the one flying keeps off it)."""
        order = {n: k for k, n in enumerate(self.pilots)}

        def keep_clear(p: Pose, vx: float, vy: float) -> tuple[float, float]:
            mine = self.pilots[name].odometry().twist
            for other, pilot in self.pilots.items():
                if other == name or pilot.landed():
                    continue
                odom = pilot.odometry()
                q, theirs = odom.pose, odom.twist
                dx, dy = p.x - q.x, p.y - q.y
                d = math.hypot(dx, dy)
                # predictive: the zone grows with the speed at which the two close in
                closing = max(0.0, -((mine.vx - theirs.vx) * dx + (mine.vy - theirs.vy) * dy)
                              / max(d, 1e-3))
                if d >= SEPARATION[0] + LOOKAHEAD * closing or \
                        abs(p.z - q.z) >= SEPARATION[1]:
                    continue
                busy = other in self.busy  # a task flies it (not hovering idle)
                if order[name] > order[other] and busy:  # give way: aside, away from it
                    ux, uy = (dx / d, dy / d) if d > 1e-3 else (0.0, 1.0)
                    return ux * STEP_ASIDE, uy * STEP_ASIDE
                if vx * dx + vy * dy < 0.0:  # first, but heading towards it: wait
                    return 0.0, 0.0
            return vx, vy

        return keep_clear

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
            if self._worker is None:  # room for every UAV's frames in flight (a search keeps
                # at most two): one UAV's frames never push out another's unseen
                self._worker = DetectionWorker(
                    self.detector, max_pending=2 * max(1, len(self.team.uavs())))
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

    def takeoff_now(self, altitude: float, robot: str | None = None) -> None:
        """Arm if landed and climb to ``altitude`` [m] (within the altitude limits); in the air
        already, refused: a take-off never sends a flying UAV down to its altitude. ``robot``:
        which UAV (default: the only one)."""
        self.limits.check_altitude(altitude)
        with self.lock:
            uav = self.team.uav if robot is None else self.pilot(robot).driver
            mode = uav.status().mode
            if mode in (FlightMode.FLYING, FlightMode.TAKING_OFF):
                raise SafetyError(f"the UAV is already in the air "
                                  f"({uav.odometry().pose.z:.1f} m)")
            if mode in (FlightMode.LANDED, None):
                uav.arm()
            uav.takeoff(altitude)

    def land_now(self, robot: str | None = None) -> None:
        """``robot`` lands now (default: every UAV)."""
        with self.lock:
            for name, pilot in self.pilots.items():
                if robot is None or name == robot:
                    pilot.driver.land()

    # ------------------------------------------------------------------ beat
    def now(self) -> float:
        return self.clock.now()

    @contextmanager
    def control(self, *robots: str) -> Iterator[None]:
        """One control step of a task driving ``robots``: under the lock, refuse to go on if
        the layer or one of them is pre-empted, update the maps (theirs, and those of the UGVs
        no task drives)."""
        with self.lock:
            if self._preempt is not None:
                raise Preempted(self._preempt)
            for name in robots:
                if name in self._preempt_robots:
                    raise Preempted(self._preempt_robots[name])
            for name, nav in self.navigators.items():
                if name in robots or name not in self.busy:
                    nav.update()
            yield

    def sleep(self, duration: float | None = None) -> None:
        """Let one control period (or ``duration``) pass on the robots' clock."""
        self.clock.sleep(self.config.dt if duration is None else duration)

    # ------------------------------------------------------------------ pre-emption
    @property
    def preempted(self) -> str | None:
        return self._preempt

    def robot_preempted(self, robot: str) -> str | None:
        """Why ``robot`` was stopped (it alone, or the whole layer), or None."""
        return self._preempt or self._preempt_robots.get(robot)

    def preempt(self, reason: str, action: str = "stop", robot: str | None = None) -> None:
        """Halt the robots now (any thread), or only ``robot``; the tasks driving them end as
        pre-empted. ``action``: ``stop``/``hold`` (UGVs stop, UAVs hold) or ``land`` (UAVs
        land)."""
        with self.lock:
            if robot is None:
                self._preempt = reason
            else:
                self._preempt_robots[robot] = reason
            self.halt(action, robot)

    def halt(self, action: str = "stop", robot: str | None = None) -> None:
        """Stop every robot (or only ``robot``): UGVs halt, UAVs hold (or land)."""
        with self.lock:
            for name, nav in self.navigators.items():
                if robot is None or name == robot:
                    nav.halt()
            for name, pilot in self.pilots.items():
                if robot is not None and name != robot:
                    continue
                if action == "land":
                    pilot.land()
                elif not pilot.landed():
                    pilot.hold()

    def clear_preempt(self) -> None:
        with self.lock:
            self._preempt = None
            self._preempt_robots.clear()


def _only(items: dict[str, Any], kind: str) -> Any:
    if len(items) != 1:
        raise LookupError(f"the team has {len(items)} {kind}s ({', '.join(items) or 'none'}); "
                          "name one")
    return next(iter(items.values()))

