"""UAV search for a digit landmark (``searchNum``, paper Figure 9A).

Coverage: a boustrophedon (lawn-mower) pattern whose lane spacing and along-track extent come from
the camera footprint at the search altitude (pinhole model: footprint = altitude * image size /
focal length, less a sticker's diagonal so a digit lies wholly in some frame). The altitude is the
highest that still shows a sticker at ``min_sticker_px`` pixels, under the ceiling; the lane
direction and starting corner are the ones that make the shortest pattern from where the UAV is.

While flying, camera frames go to the detection worker at ``frame_period``; every digit seen is
stored in the shared landmark library (pixel + pose -> floor, ``pixel_to_floor``). When the wanted
digit appears the UAV flies over it and refines the fix with near-nadir looks (sightings are
merged, weighted by confidence / altitude^2). A digit the library already holds is not searched
again: the UAV flies to it (at ``confirm_altitude``) and looks once more.

In a fleet, UAVs that look for the same digit at the same time split the area: UAV k of n flies
the pattern over the k-th of n strips side by side (``part``), each on its own altitude layer;
the first to confirm the digit ends the search of the others ("found by").

A look over a sighting waits for the detections of a frame taken after it began, and a waypoint
reached for those of the frames sent on the way; never for a moment with no frame in flight:
with asynchronous detection (real time, over ROS 2) slower than the frame period, and two
searchers sharing the detection thread, such a moment may never come (the look loop then spun
until the search timed out, and its partner with it).
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from multibot.domain.landmarks import STICKER_SIZE
from multibot.robots.control.state import NavState
from multibot.robots.events import LandmarkFound, SearchRoute, WaypointProgress
from multibot.robots.interface import CameraImage, CameraInfo
from multibot.robots.missions.base import TaskFailed, ensure_flying

if TYPE_CHECKING:
    from multibot.robots.control.uav import UavPilot
    from multibot.robots.layer import RobotLayer


class FoundElsewhere(Exception):  # noqa: N818  (a control-flow signal, not an error)
    """Another UAV of the same search confirmed the digit."""

    def __init__(self, by: str, altitude: float | None = None) -> None:
        super().__init__(by)
        self.by = by
        self.altitude = altitude  # [m] the searcher's layer: where to wait, out of the way



@dataclass(frozen=True)
class SearchConfig:
    min_sticker_px: float = 28.0  # [px] smallest sticker image the detector is trusted with
    # (perception: recall 1.0 down to ~27 px, i.e. up to 9.5 m; 28 px flies at ~9.1 m)
    brake: float = 4.0  # [m/s^2] the search's approach profile: a later, harder stop over a
    # digit (the 35 deg tilt limit allows ~7; goToPoint keeps the gentler default)
    margin: float = 0.4  # [m] extra overlap between neighbouring footprints
    frame_period: float = 0.4  # [s] camera frames sent to detection (4 m/s: 1.6 m per frame)
    min_confidence: float = 0.6
    edge_px: float = 6.0  # [px] detections whose box touches the border are partial: skipped
    confirm_altitude: float = 4.0  # [m] altitude over a digit the library already knows
    confirm_radius: float = 0.5  # [m] looks at a known digit start this close above it
    resight_radius: float = 30.0  # [m] second looks at a digit just seen start this close to
    # it: at once, on the way (the detector's floor-square check makes false sightings rare)
    confirm_looks: int = 3  # looks over a sighting before it counts as false
    max_false_sightings: int = 3
    clear_height: float = 1.8  # [m] above the highest box: horizontal flight may begin
    corner_radius: float = 1.0  # [m] head for the next waypoint this close to the current one
    gate: float = 1.0  # [m] sightings of one digit farther apart than this conflict
    timeout: float = 180.0  # [s]
    passes: int = 2  # over the pattern; the first climbs as it flies (a smaller footprint on
    # its first lane), so a digit missed there is looked for again on the way back
    hover_where_seen: bool = True  # confirm and hover at the altitude of the sighting, not
    # climbing on to the search altitude (a digit seen during the climb)


def footprint(info: CameraInfo, altitude: float) -> tuple[float, float]:
    """Floor extent (along x, along y) [m] of a nadir camera at ``altitude`` [m], yaw 0."""
    rot = np.asarray(info.rotation_body, float).reshape(3, 3)
    w, h = info.width, info.height
    corners = np.array([[0, 0], [w, 0], [0, h], [w, h]], float)
    rays = np.column_stack(((corners[:, 0] - info.cx) / info.fx,
                            (corners[:, 1] - info.cy) / info.fy, np.ones(4)))
    body = rays @ rot.T  # camera -> body (= arena at yaw 0, level)
    if np.any(body[:, 2] >= 0):
        raise ValueError("the camera does not look down")
    t = altitude / -body[:, 2]
    xs, ys = body[:, 0] * t, body[:, 1] * t
    return float(xs.max() - xs.min()), float(ys.max() - ys.min())


def search_altitude(info: CameraInfo, cfg: SearchConfig, floor: float, ceiling: float) -> float:
    """Highest altitude [m] at which a sticker still spans ``min_sticker_px``."""
    f = min(info.fx, info.fy)
    return max(floor, min(ceiling - 0.5, f * STICKER_SIZE / cfg.min_sticker_px))


def strip(half: float, part: tuple[int, int]) -> tuple[tuple[float, float], tuple[float, float]]:
    """The (x range, y range) [m] of strip k of n (``part``) side by side along x over
    ``[-half, half]^2``; the whole square for (0, 1)."""
    k, n = part
    width = 2 * half / n
    return (-half + k * width, -half + (k + 1) * width), (-half, half)


def coverage(start: tuple[float, float], half: float, extent: tuple[float, float],
             cfg: SearchConfig, part: tuple[int, int] = (0, 1)) -> list[tuple[float, float]]:
    """Waypoints [m] of a lawn-mower pattern covering ``[-half, half]^2`` (or its strip
    ``part``, see :func:`strip`) with a footprint of ``extent`` (x, y) [m]; the shortest of the
    candidate patterns from ``start``."""
    inset = STICKER_SIZE * math.sqrt(2) + cfg.margin
    ranges = strip(half, part)
    best: list[tuple[float, float]] = []
    best_len = math.inf
    for along in (0, 1):  # lanes along x, or along y
        (lo_a, hi_a), (lo_c, hi_c) = ranges[along], ranges[1 - along]
        span_a, span_c, mid_a = hi_a - lo_a, hi_c - lo_c, (lo_a + hi_a) / 2
        eff_along = max(extent[along] - inset, 0.5)
        eff_across = max(extent[1 - along] - inset, 0.5)
        n = max(1, math.ceil(span_c / eff_across))
        end = max(0.0, span_a / 2 - eff_along / 2)
        lanes = [lo_c + eff_across * (i + 0.5) * (span_c / (eff_across * n)) for i in range(n)]
        for flip_lanes, flip_dir in itertools.product((False, True), repeat=2):
            order = lanes[::-1] if flip_lanes else lanes
            pts: list[tuple[float, float]] = []
            for k, c in enumerate(order):
                a, b = (mid_a - end, mid_a + end) if (k % 2 == 0) != flip_dir else \
                    (mid_a + end, mid_a - end)
                for s in (a, b) if end > 0 else (a,):
                    pts.append((s, c) if along == 0 else (c, s))
            length = math.dist(start, pts[0]) + sum(
                math.dist(p, q) for p, q in zip(pts, pts[1:], strict=False))
            if length < best_len - 1e-9:
                best, best_len = pts, length
    return best


class Searcher:
    """Frames -> detections -> landmarks, for one search (or one flight)."""

    def __init__(self, layer: RobotLayer, uav: UavPilot, cfg: SearchConfig,
                 partners: tuple[str, ...] = ()) -> None:
        self.layer = layer
        self.uav = uav
        self.name = uav.driver.name
        self.partners = partners  # the other UAVs searching for the same digit
        self.altitude: float | None = None  # [m] its search altitude, once known
        self._tips: set[int] = set()  # digits another UAV's sighting was followed up for
        self.number: int | None = None  # the digit this search is for
        self.cfg = cfg
        self._last_stamp = -math.inf
        self._next_frame = -math.inf
        self._pending: list[tuple[int, CameraImage, Any]] = []  # (frame index, frame, future)
        self.frames = 0  # frames sent to detection (the last one's index)
        self.read = 0  # index of the last frame whose detections were read

    def _tip(self, wanted: int | None) -> tuple[float, float] | None:
        """In a fleet: the wanted digit as another UAV saw it in passing (once per search),
        for this one to look at."""
        if wanted is None or wanted in self._tips:
            return None
        mark = self.layer.landmarks.get(wanted)
        if mark is None or mark.source == self.name or mark.source not in self.layer.pilots \
                or mark.source in self.partners:  # a partner confirms its own sightings
            return None
        self._tips.add(wanted)
        self.layer.say(f"{mark.source} saw number {wanted} on its way; {self.name} looks.",
                       robot=self.name, task="searchNum")
        return mark.x, mark.y

    @property
    def pending(self) -> bool:
        """Frames sent whose detections have not been read yet."""
        return bool(self._pending)

    def settled(self, upto: int) -> bool:
        """Every frame sent up to index ``upto`` has been read (or dropped by the worker)."""
        return all(index > upto for index, _, _ in self._pending)

    def poll(self, wanted: int | None) -> tuple[float, float] | None:
        """Send a frame if one is due, collect finished detections; the wanted digit's floor
        position if it was seen in this step."""
        layer, now = self.layer, self.layer.now()
        by = layer.found.get(self.number) if self.number is not None else None
        if by is not None and by in self.partners:
            raise FoundElsewhere(by, self.altitude)
        tip = self._tip(wanted)
        if tip is not None:
            return tip
        # real-time mode: no new frame while two wait, so none is dropped unseen
        busy = not layer.config.sync_detection and len(self._pending) >= 2
        if now >= self._next_frame and not busy:
            frame = self.uav.driver.camera()
            if frame is not None and frame.stamp > self._last_stamp:
                self._last_stamp = frame.stamp
                self._next_frame = now + self.cfg.frame_period
                self.frames += 1
                self._pending.append((self.frames, frame,
                                      layer.detection_worker().submit(frame)))
        found = None
        still: list[tuple[int, CameraImage, Any]] = []
        for index, frame, fut in self._pending:
            if layer.config.sync_detection or fut.done():
                if fut.cancelled():  # dropped by the worker, behind: not a look
                    continue
                for number, x, y in self._floor_fixes(frame, fut.result(timeout=30.0)):
                    if number == wanted:
                        found = (x, y)
                self.read = max(self.read, index)
            else:
                still.append((index, frame, fut))
        self._pending = still
        if still:  # real-time mode: let the detection thread run (it shares the interpreter)
            time.sleep(0)
        return found

    def _floor_fixes(self, frame: CameraImage,
                     detections: list[Any]) -> list[tuple[int, float, float]]:
        info, out = frame.info, []
        for det in detections:
            edge = self.cfg.edge_px + float(getattr(det, "size_px", 0.0)) / 2
            if det.confidence < self.cfg.min_confidence or not (
                    edge <= det.u <= info.width - 1 - edge
                    and edge <= det.v <= info.height - 1 - edge):
                continue
            try:
                x, y = self.layer.pixel_to_floor(det.u, det.v, info, frame.pose)
            except ValueError:  # the pixel's ray misses the floor
                continue
            if not (math.isfinite(x) and math.isfinite(y)):
                continue
            # near-nadir, low looks count more (less tilt and pixel error on the floor)
            off = math.hypot(det.u - info.cx, det.v - info.cy) / (0.25 * info.width)
            weight = float(det.confidence) / (max(frame.pose.z, 1.0) ** 2 * (1.0 + off * off))
            old = self.layer.landmarks.get(int(det.number))
            replace = False
            if old is not None and math.hypot(old.x - x, old.y - y) > self.cfg.gate:
                if weight <= old.weight:  # a conflicting, weaker sighting: not merged
                    continue
                replace = True  # a conflicting, better sighting: it replaces the old fix
            mark = self.layer.landmarks.add(int(det.number), x, y, self.name, weight=weight,
                                            replace=replace)
            if mark.sightings == 1:
                self.layer.emit(LandmarkFound(
                    message=f"Saw number {mark.number} at ({mark.x:.2f}, {mark.y:.2f}).",
                    robot=self.name, task="searchNum", landmark=mark))
            out.append((int(det.number), x, y))
        return out


def _fly(layer: RobotLayer, uav: UavPilot, searcher: Searcher | None, wanted: int | None,
         x: float, y: float, z: float, deadline: float, within: float = 0.0,
         brake: float | None = None) -> tuple[float, float] | None:
    """Fly to (x, y, z); with a ``searcher``, stop early when ``wanted`` is seen; with
    ``within`` [m], return once that close horizontally; ``brake`` [m/s^2]: the approach
    profile's deceleration (default: the searcher's)."""
    name = uav.driver.name
    if brake is None and searcher is not None:
        brake = searcher.cfg.brake
    uav.begin_goto(x, y, z, yaw=0.0, brake=brake)
    arrived: int | None = None  # the last frame sent before arriving
    while True:
        with layer.control(name):
            state = uav.step_goto()
            p = uav.odometry().pose
            if within > 0 and math.hypot(p.x - x, p.y - y) < within:
                return None
            seen = searcher.poll(wanted) if searcher is not None else None
            if seen is not None:
                return seen
            if state is NavState.ARRIVED:
                if searcher is None:
                    return None
                if arrived is None:
                    arrived = searcher.frames
                if searcher.settled(arrived):  # every frame sent on the way has been looked at
                    return None
            if layer.now() > deadline:
                layer.halt(robot=name)
                raise TaskFailed("the search timed out")
        layer.sleep()


def _hover_altitude(layer: RobotLayer, uav: UavPilot, alt: float, cfg: SearchConfig) -> float:
    """Altitude [m] to look again and hover at once a digit is seen: where the UAV is now (plus
    its stopping distance while climbing), clear of the boxes, at most the search altitude."""
    odom = uav.odometry()
    climb = max(odom.twist.vz, 0.0)
    z = odom.pose.z + climb * climb / (2 * layer.config.uav.brake)
    floor = max(layer.limits.altitude_min, cfg.clear_height)
    return max(floor, min(alt, z))


def _confirm(layer: RobotLayer, searcher: Searcher, number: int, z: float, deadline: float,
             cfg: SearchConfig, within: float | None = None) -> bool:
    """Fly over the stored fix of ``number`` and look again; whether the digit is there."""
    mark = layer.landmarks.get(number)
    if mark is None:  # a partner's look found it not there and dropped it meanwhile
        return False
    uav = searcher.uav
    _fly(layer, uav, searcher, None, mark.x, mark.y, z, deadline,
         within=cfg.confirm_radius if within is None else within)
    for _ in range(cfg.confirm_looks):
        before, seen = searcher.frames, None
        while searcher.read <= before:  # until a frame taken since has been looked at
            with layer.control(searcher.name):
                uav.step_goto()
                seen = searcher.poll(number) or seen
                if layer.now() > deadline:
                    raise TaskFailed("the search timed out")
            layer.sleep()
        if seen is not None:
            return True
    return False


def search_for(layer: RobotLayer, uav: UavPilot, number: int, cfg: SearchConfig | None = None,
               *, part: tuple[int, int] = (0, 1),
               partners: tuple[str, ...] = ()) -> dict[str, Any]:
    """UAV ``uav`` finds ``number``, hovers over it, stores it; returns its ``x``, ``y`` [m].
    With ``partners`` (the other UAVs of a search for the same digit) it searches strip
    ``part`` only and ends as soon as one of them has confirmed the digit."""
    name = uav.driver.name
    with layer.lock:
        layer.searching.setdefault(number, set()).add(name)
    try:
        return _search(layer, uav, number, cfg or SearchConfig(), part, partners)
    except FoundElsewhere as exc:
        with layer.lock:  # out of the finder's way: up (or down) to its own layer, and hover
            p = uav.odometry().pose
            uav.hold()
            if exc.altitude is not None:
                uav.driver.set_position(p.x, p.y, exc.altitude)
        mark = layer.landmarks.get(number)
        layer.say(f"{exc.by} found number {number}; {name} stops searching.", robot=name,
                  task="searchNum")
        if mark is None:
            raise TaskFailed(f"{exc.by} found number {number} but lost it") from None
        return {"x": round(mark.x, 3), "y": round(mark.y, 3), "number": number,
                "found_by": exc.by}
    finally:
        with layer.lock:
            layer.searching.get(number, set()).discard(name)


def _wait_for_partners(layer: RobotLayer, searcher: Searcher, number: int,
                       deadline: float) -> None:
    """Hover until a partner confirms ``number`` (``FoundElsewhere``) or all have given up."""
    with layer.lock:  # this one has given up: a partner that ends its strip does not wait for it
        layer.searching.get(number, set()).discard(searcher.name)
    while True:
        with layer.control(searcher.name):
            searcher.uav.step_goto()
            searcher.poll(number)
            if not layer.searching.get(number, set()) & set(searcher.partners):
                return
            if layer.now() > deadline:
                raise TaskFailed("the search timed out")
        layer.sleep()


def _search(layer: RobotLayer, uav: UavPilot, number: int, cfg: SearchConfig,
            part: tuple[int, int], partners: tuple[str, ...]) -> dict[str, Any]:
    name = uav.driver.name
    deadline = layer.now() + cfg.timeout
    lim = layer.limits
    known = layer.landmarks.get(number)
    searcher = Searcher(layer, uav, cfg, partners)
    frame = uav.driver.camera()
    while frame is None:
        with layer.control(name):
            frame = uav.driver.camera()
        layer.sleep()
    alt = layer.altitude_for(name, search_altitude(frame.info, cfg, lim.altitude_min,
                                                   lim.altitude_max), high=True)
    searcher.altitude, searcher.number = alt, number
    z_confirm = layer.altitude_for(
        name, max(lim.altitude_min, min(cfg.confirm_altitude, lim.altitude_max)))
    # take off straight to the altitude the task flies at; head off once clear of the boxes
    ensure_flying(layer, uav, deadline, alt if known is None else z_confirm, cfg.clear_height)
    z = alt
    if known is not None:
        layer.say(f"Number {number} is known at ({known.x:.2f}, {known.y:.2f}); flying there.",
                  robot=name, task="searchNum")
        if _confirm(layer, searcher, number, z_confirm, deadline, cfg):
            z = z_confirm
        else:
            layer.say(f"Number {number} is not where it was recorded; searching for it.",
                      robot=name, task="searchNum")
            layer.landmarks.remove(number)
            known = None
    if known is None:
        p = uav.odometry().pose
        route = coverage((p.x, p.y), lim.half_extent, footprint(frame.info, alt), cfg, part)
        # a larger site takes longer to cover: every pass at the speed limit, and half again
        length = sum(math.dist(a, b) for a, b in zip([(p.x, p.y), *route], route, strict=False))
        deadline = max(deadline, layer.now() + 1.5 * cfg.passes * length / lim.uav_speed_max)
        layer.emit(SearchRoute(message="Searching for target…", robot=name, task="searchNum",
                               number=number, altitude=round(alt, 2),
                               waypoints=tuple((float(x), float(y)) for x, y in route)))
        i, false_sightings, passes = 0, 0, 1
        # a strip shared out among UAVs looking for other digits: once it is flown, the rest
        # of the arena (their sightings come as tips meanwhile)
        widen = part[1] > 1 and not partners
        while True:
            if i >= len(route) and widen:
                widen = False
                q = uav.odometry().pose
                route, i = coverage((q.x, q.y), lim.half_extent, footprint(frame.info, alt),
                                    cfg), 0
                layer.say(f"Number {number} is not in {name}'s share; searching the rest.",
                          robot=name, task="searchNum")
                layer.emit(SearchRoute(message="", robot=name, task="searchNum", number=number,
                                       altitude=round(alt, 2),
                                       waypoints=tuple((float(x), float(y)) for x, y in route)))
            if i >= len(route) and passes < cfg.passes:  # back along the pattern, at altitude
                route, i, passes = route[::-1], 1, passes + 1
                layer.say(f"Number {number} not seen yet; searching again on the way back.",
                          robot=name, task="searchNum")
            if i >= len(route):
                if partners:
                    _wait_for_partners(layer, searcher, number, deadline)
                    raise TaskFailed(f"number {number} was not found in the arena (searched by "
                                     f"{', '.join((name, *partners))})")
                raise TaskFailed(f"number {number} was not found in the arena")
            wx, wy = route[i]
            layer.emit(WaypointProgress(robot=name, task="searchNum", waypoint=i,
                                        waypoints=len(route), frames=searcher.frames))
            last = i == len(route) - 1  # corners are cut: no stop at inner waypoints
            seen = _fly(layer, uav, searcher, number, wx, wy, alt, deadline,
                        within=0.0 if last else cfg.corner_radius)
            if seen is None:
                i += 1
                continue
            z_look = _hover_altitude(layer, uav, alt, cfg) if cfg.hover_where_seen else alt
            if _confirm(layer, searcher, number, z_look, deadline, cfg, cfg.resight_radius):
                z = z_look
                break
            false_sightings += 1  # not there on a second look: forget it, fly on
            if not partners:  # (a partner may be confirming that fix now: it decides)
                layer.landmarks.remove(number)
            if false_sightings > cfg.max_false_sightings:
                raise TaskFailed(f"number {number} was seen {false_sightings} times but never "
                                 "confirmed on a second look")
    mark = layer.landmarks.get(number)
    if mark is None:  # dropped by a partner's failed second look just now
        raise TaskFailed(f"number {number} was confirmed, then dropped by {', '.join(partners)}")
    with layer.lock:
        layer.found[number] = name
    _fly(layer, uav, None, None, mark.x, mark.y, z, deadline, brake=cfg.brake)
    layer.say(f"Searching for target with coordinates ({mark.x:.2f},{mark.y:.2f}).",
              robot=name, task="searchNum")
    return {"x": round(mark.x, 3), "y": round(mark.y, 3), "number": number}
