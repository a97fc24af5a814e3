"""The robots an operator session drives: world, robots, dispatcher, views.

The robots come from the backend named by ``robots`` (multibot/app/robots.py; the built-in
simulator runs in its own background thread at ``realtime_factor`` x real time, so the world
moves whether a plan runs, an operator drives by hand, or nobody does). Every view shows what
the robot layer believes (its pose estimates, its map, the landmarks it found); the simulator's
ground truth is there only as ``truth()``, for an optional overlay, and None with real robots.
The dispatcher (multibot/core/dispatch.py) executes plans on the same ``RobotTeam`` and writes
what the UAV finds into the shared ``LandmarkLibrary``. This module also turns what the robots
know into pictures for the dashboard: a robot's camera frame with its detections drawn on it
(JPEG; the UAV's downward camera by default, in a fleet any robot's), and each UGV's occupancy
grid as it grows (PNG, north up). In a fleet every view is per robot: each UGV's path and map,
each UAV's search route, each camera with its own detections.
"""

from __future__ import annotations

import hashlib
import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np

from multibot.app.robots import DEFAULT_ROBOTS, open_robots
from multibot.core.dispatch import Dispatcher
from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.tasks import Plan
from multibot.robots.events import (
    MissionEvent,
    PathPlanned,
    SearchRoute,
    TaskFinished,
    WaypointProgress,
)
from multibot.robots.interface import FlightMode, UavDriver
from multibot.sim.world import WorldSpec
from multibot.sim.worldgen import generate_world

DETECT_PERIOD = 0.5  # [s] at most this often the camera view runs the digit detector
GRID_PERIOD = 1.0  # [s] at most this often the occupancy grid picture is redrawn
JPEG_QUALITY = 80
OCCUPIED, FREE = 0.645, 0.401  # probability above / below: drawn occupied / free (the
# robot layer's log-odds thresholds 0.6 and -0.4)

EventSink = Callable[[MissionEvent], None]
GridEntry = tuple[float, int, bytes, dict[str, Any], bytes]  # drawn at, version, digest, meta, png
AT_REST = {"uav": 0.1, "ugv": 0.02}  # [m/s] measured speed under which a stopped robot is at rest
MOVING_AGAIN = {"uav": 0.4, "ugv": 0.1}  # [m/s] a halted robot this fast was given a new command


@dataclass
class Halting:
    """A robot braking after STOP, followed on its own odometry until it is at rest."""

    kind: str  # "uav" or "ugv"
    since: float  # [s] time of the stop (the robots' clock)
    x: float  # [m] where it was when the stop came (its estimate)
    y: float
    at_rest: bool = False
    reported: bool = False  # the log has said that it halted


class Runtime:
    """Robots + team + dispatcher + landmark library for one session."""

    def __init__(self, *, seed: int, realtime_factor: float, library: CompetencyLibrary,
                 on_event: EventSink, world: WorldSpec | None = None,
                 robots: str = DEFAULT_ROBOTS) -> None:
        self.world = world or generate_world(seed)
        self.library = library.for_site(self.world.site).for_fleet(
            r.name for r in self.world.robots)
        self.realtime_factor = realtime_factor
        self.backend = open_robots(robots, self.world, seed=seed, realtime_factor=realtime_factor)
        self.team = self.backend.team
        self.landmarks = LandmarkLibrary()
        self._on_event = on_event
        self.dispatcher = Dispatcher(self.team, self.library, self.landmarks,
                                     on_event=self._dispatch_event, site=self.world.site)
        self._path: list[list[float]] | None = None
        self._paths: dict[str, list[list[float]]] = {}  # each UGV's latest planned path
        self._routes: dict[str, dict[str, Any]] = {}  # each searching UAV's route
        self._detector: Any = None
        self._detector_tried = False
        self._camera_cache: dict[str, tuple[tuple[float, bool], bytes]] = {}
        self._camera_seen = False
        self._detections: dict[str, tuple[float, list[dict[str, Any]]]] = {}
        self._last_detect: dict[str, float] = {}
        self._grids: dict[str, GridEntry] = {}
        self._view_lock = threading.Lock()
        self._halting: dict[str, Halting] = {}

    # ------------------------------------------------------------------ life cycle
    def start(self) -> None:
        self.backend.start(self.realtime_factor)

    def close(self) -> None:
        self.stop()
        self.dispatcher.close()
        self.backend.close()

    def now(self) -> float:
        return self.team.clock.now()

    # ------------------------------------------------------------------ plans
    def vet(self, plan: Plan) -> Plan:
        """``plan``, or the same tasks with ``error`` where the robot layer refuses them."""
        return self.dispatcher.vet(plan)

    def execute(self, plan: Plan) -> list[dict[str, Any]]:
        """Run ``plan`` to its end (or its first failure, or a stop); results as dicts, one
        per task run, as ``multibot run --json`` gives them."""
        self._path = None
        self._paths.clear()
        self._routes.clear()
        self._halting.clear()
        return [r.to_dict() for r in self.dispatcher.execute(plan)]

    def stop(self, action: str = "stop", robot: str | None = None) -> None:
        """Pre-empt the dispatcher now: ``stop``/``hold`` (UGV stops, UAV holds) or ``land``;
        every robot, or only ``robot``. The robots brake; :meth:`motion` follows each on its
        odometry until it is at rest."""
        if robot is None:
            {"stop": self.dispatcher.stop, "hold": self.dispatcher.hold,
             "land": self.dispatcher.land}[action]()
        else:
            self.dispatcher.stop(robot, action)
        now = self.now()
        for name, driver in self.team.robots.items():
            if robot is not None and name != robot:
                continue
            if isinstance(driver, UavDriver):
                if action == "land" or driver.status().mode in (None, FlightMode.LANDED):
                    continue  # landing, or on the ground: nothing to brake
                kind = "uav"
            else:
                kind = "ugv"
            pose = driver.odometry().pose
            self._halting[name] = Halting(kind, now, pose.x, pose.y)

    def _odometry(self, robot: str) -> Any:
        return self.team.robots[robot].odometry()

    def _speed(self, robot: str) -> float:
        """[m/s] the robot's own measured speed (odometry), not the simulator's truth."""
        t = self._odometry(robot).twist
        return math.sqrt(t.vx * t.vx + t.vy * t.vy + t.vz * t.vz)

    def motion(self, robot: str) -> str | None:
        """``braking`` or ``halted`` for a robot stopped by STOP (from its measured speed), None
        when no stop applies (none came, or it has been given something new to do since)."""
        halt = self._halting.get(robot)
        if halt is None:
            return None
        speed = self._speed(robot)
        if halt.at_rest and speed > MOVING_AGAIN[halt.kind]:
            self._halting.pop(robot, None)
            return None
        if speed < AT_REST[halt.kind]:
            halt.at_rest = True
            return "halted"
        return "braking" if not halt.at_rest else "halted"

    def newly_halted(self) -> list[tuple[str, dict[str, float]]]:
        """Robots that came to rest since the last call: (robot, figures of the stop)."""
        out = []
        for robot, halt in list(self._halting.items()):
            if halt.reported:
                continue
            if self.motion(robot) == "halted":
                halt.reported = True
                pose = self._odometry(robot).pose
                out.append((robot, {"x": pose.x, "y": pose.y, "z": pose.z,
                                    "distance": math.hypot(pose.x - halt.x, pose.y - halt.y),
                                    "seconds": self.now() - halt.since}))
        return out

    def tick(self) -> None:
        """Between plans, keep the UGV's map and pose estimate current (manual driving)."""
        self.dispatcher.refresh()

    def _dispatch_event(self, event: MissionEvent) -> None:
        """A dispatcher event (paper Table 1 messages, progress, path) to the session."""
        robot = event.robot or ""
        if isinstance(event, PathPlanned):
            self._path = [[round(x, 3), round(y, 3)] for x, y in event.path] or None
            if self._path is None:
                self._paths.pop(robot, None)
            else:
                self._paths[robot] = self._path
        elif isinstance(event, SearchRoute):
            self._routes[robot] = {"route": [[round(x, 3), round(y, 3)]
                                             for x, y in event.waypoints], "next": 0}
        elif isinstance(event, WaypointProgress) and robot in self._routes:
            route = self._routes[robot]
            route["next"] = max(route["next"], event.waypoint)
        elif isinstance(event, TaskFinished) and event.task == "searchNum":
            self._routes.pop(robot, None)
        self._on_event(event)

    # ------------------------------------------------------------------ views
    def robots(self) -> dict[str, dict[str, Any]]:
        """Each robot as the robot layer sees it: estimated pose, state (``braking`` and
        ``halted`` after STOP, from its odometry), battery."""
        out = {name: view.to_dict() for name, view in self.dispatcher.robots().items()}
        for name, view in out.items():
            view["state"] = self.motion(name) or view.get("state")
        return out

    def truth(self) -> dict[str, dict[str, float]] | None:
        """The simulator's true poses, for the optional overlay; None with real robots."""
        truth = self.backend.truth()
        if truth is None:
            return None
        return {name: {"x": p.x, "y": p.y, "z": p.z, "yaw": p.yaw} for name, p in truth.items()}

    def planned_path(self) -> list[list[float]] | None:
        """The latest planned path [m] (Theta*-APF) of any UGV, as its last ``path`` event
        gave it."""
        return self._path

    def planned_paths(self) -> dict[str, list[list[float]]]:
        """Each UGV's latest planned path [m], by robot name (the UGVs that planned one)."""
        return dict(self._paths)

    def search_routes(self) -> dict[str, dict[str, Any]]:
        """Each searching UAV's route: ``{"route": [[x, y], ...], "next": waypoint index}``."""
        return {name: dict(r) for name, r in self._routes.items()}

    def _ugv_name(self, robot: str | None) -> str | None:
        """``robot`` if it is a UGV here (else a refusal); None: the first UGV (None if none)."""
        ugvs = self.team.ugvs()
        if robot is None:
            return next(iter(ugvs), None)
        if robot not in ugvs:
            raise RefusalError(f"no UGV {robot!r}; the UGVs are {', '.join(ugvs) or 'none'}")
        return robot

    def grid_meta(self, robot: str | None = None) -> dict[str, Any] | None:
        """The picture's version and extent of a UGV's map (``robot``; the first UGV)."""
        entry = self._render_grid(robot)
        return None if entry is None else {"version": entry[1], **entry[3]}

    def grids_meta(self) -> dict[str, dict[str, Any]]:
        """:meth:`grid_meta` of every UGV that has mapped something, by name."""
        metas = {name: self.grid_meta(name) for name in self.team.ugvs()}
        return {name: meta for name, meta in metas.items() if meta is not None}

    def grid_png(self, robot: str | None = None) -> bytes | None:
        entry = self._render_grid(robot)
        return None if entry is None else entry[4]

    def _render_grid(self, robot: str | None) -> GridEntry | None:
        """A UGV's occupancy grid (the dispatcher's view) as an RGBA picture, north up;
        redrawn at most every GRID_PERIOD, and only when it changed."""
        name = self._ugv_name(robot)
        if name is None:
            return None
        with self._view_lock:
            now = time.monotonic()
            last = self._grids.get(name)
            if last is not None and now - last[0] < GRID_PERIOD:
                return last
            prob, (x0, y0), res = self.dispatcher.occupancy(name)
            prob = np.asarray(prob, np.float32)
            occupied, free = prob > OCCUPIED, prob < FREE
            digest = hashlib.blake2b(np.packbits(occupied).tobytes()
                                     + np.packbits(free).tobytes(), digest_size=8).digest()
            if last is not None and digest == last[2]:
                self._grids[name] = (now, *last[1:])
                return self._grids[name]
            if not occupied.any() and not free.any():  # nothing mapped yet
                return None
            img = np.zeros((*prob.shape, 4), np.uint8)  # BGRA, transparent where unknown
            img[free] = (70, 60, 50, 90)
            img[occupied] = (60, 80, 230, 230)
            ok, png = cv2.imencode(".png", np.ascontiguousarray(np.flipud(img)))
            if not ok:
                return last
            ny, nx = prob.shape
            meta = {"extent": [x0, x0 + nx * res, y0, y0 + ny * res], "resolution": res}
            shown = 1 if last is None else last[1] + 1
            self._grids[name] = (now, shown, digest, meta, png.tobytes())
            return self._grids[name]

    def _first_uav(self) -> str:
        """The UAV whose camera the dashboard shows unless told another: the first."""
        return next(iter(self.team.uavs()))

    def _camera_name(self, robot: str | None) -> str:
        if robot is None:
            return self._first_uav()
        if robot not in self.team.robots:
            raise RefusalError(f"no robot {robot!r}; the robots are {', '.join(self.team.robots)}")
        return robot

    def has_camera(self) -> bool:
        """Whether the first UAV's camera has produced a frame (asked once: frames cost a
        render)."""
        if not self._camera_seen:
            self._camera_seen = self.team.robots[self._first_uav()].camera() is not None
        return self._camera_seen

    def cameras(self) -> list[str]:
        """The robots whose camera the dashboard offers: in a fleet (several robots of a type)
        every robot, UAVs (downward) first, then UGVs (front); else the UAV, once it has a
        frame. Not probed: a camera is rendered only while someone looks at it."""
        uavs, ugvs = self.team.uavs(), self.team.ugvs()
        if len(uavs) > 1 or len(ugvs) > 1:
            return [*uavs, *ugvs]
        return [self._first_uav()] if self.has_camera() else []

    def detections(self, robot: str | None = None) -> list[dict[str, Any]]:
        """What the detector found in the camera view of ``robot`` (the first UAV), lately."""
        stamp, found = self._detections.get(self._camera_name(robot), (0.0, []))
        return found if time.monotonic() - stamp < 2 * DETECT_PERIOD + 0.5 else []

    def detections_by_robot(self) -> dict[str, list[dict[str, Any]]]:
        """:meth:`detections` of every camera looked at lately, by robot name."""
        return {name: self.detections(name) for name in self._detections}

    def camera_jpeg(self, detect: bool = True, robot: str | None = None) -> bytes | None:
        """The latest frame of ``robot``'s camera (the first UAV's downward one; a UGV's looks
        ahead), with the digit detector's findings drawn on it (``detect``; off, the raw frame,
        as a participant flying by hand sees it)."""
        name = self._camera_name(robot)
        frame = self.team.robots[name].camera()
        if frame is None:
            return None
        with self._view_lock:
            key = (frame.stamp, detect)
            cached = self._camera_cache.get(name)
            if cached is not None and cached[0] == key:
                return cached[1]
            img = np.ascontiguousarray(frame.image).copy()
            if detect:
                self._draw_detections(img, name)
            else:
                self._detections.pop(name, None)
            ok, jpg = cv2.imencode(".jpg", img, [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
            if not ok:
                return None
            self._camera_cache[name] = (key, jpg.tobytes())
            return self._camera_cache[name][1]

    def _draw_detections(self, img: np.ndarray, robot: str) -> None:
        now = time.monotonic()
        if now - self._last_detect.get(robot, 0.0) >= DETECT_PERIOD:
            self._last_detect[robot] = now
            detector = self._get_detector()
            if detector is not None:
                found = [{"number": d.number, "confidence": round(d.confidence, 3),
                          "u": d.u, "v": d.v, "corners": [list(c) for c in d.corners]}
                         for d in detector.detect(img)]
                self._detections[robot] = (now, found)
        for d in self.detections(robot):
            pts = np.array(d["corners"], np.int32).reshape(-1, 1, 2)
            cv2.polylines(img, [pts], True, (60, 220, 60), 2, cv2.LINE_AA)
            label = f"{d['number']} {d['confidence']:.2f}"
            org = (int(d["u"]) - 20, int(min(p[1] for p in d["corners"])) - 6)
            cv2.putText(img, label, org, cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 0), 4, cv2.LINE_AA)
            cv2.putText(img, label, org, cv2.FONT_HERSHEY_SIMPLEX, 0.6, (60, 220, 60), 2,
                        cv2.LINE_AA)

    def _get_detector(self) -> Any:
        if not self._detector_tried:
            self._detector_tried = True
            try:
                from multibot.robots.perception.detector import DigitDetector

                self._detector = DigitDetector()
            except (ImportError, FileNotFoundError, OSError):
                self._detector = None  # no model yet: the camera view shows the raw frame
        return self._detector
