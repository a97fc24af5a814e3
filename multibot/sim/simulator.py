"""The built-in simulator behind the robot seam (multibot/robots/interface.py).

Fixed step (``dt`` = 1/240 s), deterministic: every random number comes from generators seeded
from ``seed`` (one ``SeedSequence`` stream per sensor; the lazily produced sensors draw from a
generator keyed by (seed, sensor, tick), so their noise does not depend on who asked when).

Time advances only through the clock: ``team().clock.sleep(dt)`` steps the world by ``dt`` (the
robot layer's loop is ``read sensors; send commands; clock.sleep(0.05)``). Driver calls return at
once. With ``realtime_factor`` set, ``sleep`` also waits wall time (sim time / factor); with
``start()`` a background thread advances the world at that pace and ``sleep`` only waits for
it (the operator interfaces). ``snapshot()`` is safe to call from any thread.

Sensor rates are divisors of the physics rate, each sampled on its tick: UAV state estimate
60 Hz, LiDAR 10 Hz, downward camera 30 Hz, front camera 10 Hz. Scans and frames are computed
when asked for (from the pose stored at their tick) unless ``eager_sensors`` is set.

Any fleet the world names (``uav``, ``ugv``, or ``uav1`` ... ``ugv2``): every robot has its own
vehicle, estimator, sensors and noise streams (the first robot of each type keeps the streams a
one-UAV, one-UGV world has always had, so its runs are unchanged). Each UGV's LiDAR and cameras
see the other UGVs, and a UGV touching another counts a collision, as one touching a box does;
two UAVs closer than ``UAV_SEPARATION`` count one too.

Parallel branches (``enter_branch``/``leave_branch``, headless only): while several threads
drive robots, time advances only once every one of them sleeps, to the earliest wake-up, so
the branches see one world at one pace, deterministically.
"""

from __future__ import annotations

import math
import threading
import time
from typing import Any

import numpy as np

from multibot.domain.angles import wrap_angle
from multibot.domain.fleet import robot_type
from multibot.robots.camera import rotation_world_body
from multibot.robots.interface import CameraImage, CameraInfo, FlightMode, Imu, Pose
from multibot.sim.camera import GreyFrame, add_grey_noise, box_may_be_seen, render_grey
from multibot.sim.config import STREAM, UGV_BODY, UGV_COLOUR, SimConfig, SimEvent, TickRng
from multibot.sim.lidar import Lidar
from multibot.sim.quadrotor import Quadrotor
from multibot.sim.ugv import Ugv
from multibot.sim.world import Box, WorldSpec
from multibot.sim.worldgen import generate_world

__all__ = ["SimConfig", "SimEvent", "Simulator", "TickRng"]

G = 9.81  # [m/s^2]
UAV_SEPARATION = 0.8  # [m] two UAVs closer than this (centres) have collided
EXTRA_STREAM = 16  # noise streams of the k-th robot of a type: the first one's + 16 k


def _extra_seed(seed: int, what: str, k: int) -> np.random.SeedSequence:
    """The seed of the k-th (k >= 1) robot's ``what`` generator."""
    return np.random.SeedSequence([seed, STREAM[what], k])


class Simulator:
    """A world, its robots and sensors; ``multibot.sim.drivers.sim_team`` hands out the seam's
    drivers over it (through ``lock`` and the public methods below)."""

    def __init__(self, world: WorldSpec, *, seed: int = 0, config: SimConfig | None = None,
                 realtime_factor: float | None = None) -> None:
        if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
        if realtime_factor is not None and not realtime_factor > 0:
            raise ValueError(f"realtime_factor must be positive, got {realtime_factor!r}")
        self.world = world
        self.seed = int(seed)
        self.config = cfg = config or SimConfig()
        self.realtime_factor = realtime_factor
        self.events: list[SimEvent] = []
        self.lock = threading.RLock()
        self._cond = threading.Condition(self.lock)
        self.step_count = 0
        seeds = np.random.SeedSequence(self.seed).spawn(len(STREAM) + 1)
        self._rng_wind = np.random.default_rng(seeds[len(STREAM)])
        self._tick_rngs: dict[tuple[str, str], TickRng] = {}
        self.quads: dict[str, Quadrotor] = {}
        self.ugvs: dict[str, Ugv] = {}
        self._est_rng: dict[str, np.random.Generator] = {}
        for start in world.robots:
            kind = robot_type(start.name)
            if kind == "uav":
                k = len(self.quads)
                self.quads[start.name] = Quadrotor(start.x, start.y, start.yaw, cfg.quad)
                self._est_rng[start.name] = np.random.default_rng(
                    seeds[STREAM["uav_est"]] if k == 0 else _extra_seed(self.seed, "uav_est", k))
            elif kind == "ugv":
                k = len(self.ugvs)
                rng = np.random.default_rng(seeds[STREAM["ugv"]] if k == 0
                                            else _extra_seed(self.seed, "ugv", k))
                self.ugvs[start.name] = Ugv(world, start.x, start.y, start.yaw, rng, cfg.ugv)
        if not self.quads or not self.ugvs:
            raise ValueError("the world needs at least one UAV and one UGV")
        for name, u in self.ugvs.items():
            u.others = [o for n, o in self.ugvs.items() if n != name]
        # the first robot of each type under its old attribute (tests, benchmarks)
        self.quad = next(iter(self.quads.values()))
        self.ugv = next(iter(self.ugvs.values()))
        self._index = {name: i for names in (list(self.quads), list(self.ugvs))
                       for i, name in enumerate(names)}
        self.lidar = Lidar(world, cfg.lidar)
        self._div_est = cfg.divisor(cfg.estimator_rate)
        self._div_cam = cfg.divisor(cfg.camera_rate)
        self._div_front = cfg.divisor(cfg.front_camera_rate)
        self._div_lidar = cfg.divisor(cfg.lidar.rate)
        self._div_tick = math.gcd(self._div_est, self._div_cam, self._div_front, self._div_lidar)
        self._est_bias = {name: [0.0, 0.0, 0.0, 0.0] for name in self.quads}  # x, y, z, yaw
        self._gust = (0.0, 0.0)  # [m/s]
        self._est: dict[str, tuple[float, Pose, tuple[float, float, float]]] = {}
        self._ticks: dict[tuple[str, str], tuple[int, Any]] = {}
        # [s] spent and count, per part: physics steps and each sensor produced (benchmarks)
        self.timing: dict[str, tuple[float, int]] = {
            k: (0.0, 0) for k in ("physics", "lidar", "camera", "front")}
        self._cache: dict[tuple[str, str], tuple[int, Any]] = {}
        self._clean: dict[tuple[str, str], tuple[Any, GreyFrame]] = {}
        self._was_airborne = {name: False for name in self.quads}
        self._battery_warned = {name: False for name in self.quads}
        self._close_uavs: set[tuple[str, str]] = set()
        self.uav_collisions = 0
        self.uav_contacts = {name: 0 for name in self.quads}  # separation losses, per UAV
        self._branches = 0  # threads stepping the world together (enter_branch)
        self._waiting: dict[tuple[str, int], float] = {}  # their wake-ups [s], by thread
        self._sample(0)
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._pace: tuple[float, float, float] | None = None  # (wall, sim, factor) anchor

    def _rng(self, sensor: str, robot: str) -> TickRng:
        """The counter-based generator of ``sensor`` on ``robot`` (the first robot of a type
        keeps the one-robot stream)."""
        key = (sensor, robot)
        rng = self._tick_rngs.get(key)
        if rng is None:
            rng = TickRng(self.seed, STREAM[sensor] + EXTRA_STREAM * self._index[robot])
            self._tick_rngs[key] = rng
        return rng

    @classmethod
    def from_seed(cls, seed: int, **options: Any) -> Simulator:
        """The generated world of ``seed``, simulated with the same seed."""
        return cls(generate_world(seed), seed=seed, **options)

    # ------------------------------------------------------------------ time
    @property
    def time(self) -> float:
        """Simulated time [s] (exact multiple of ``dt``)."""
        return self.step_count * self.config.dt

    def step(self, n: int = 1) -> None:
        """Advance ``n`` physics steps."""
        dt = self.config.dt
        with self.lock:
            t0 = time.perf_counter()
            before = dict(self.timing)
            quads, ugvs, tick = list(self.quads.values()), list(self.ugvs.items()), self._div_tick
            several = len(quads) > 1
            for _ in range(n):
                for quad in quads:
                    quad.step(dt)
                for _, ugv in ugvs:
                    ugv.step(dt)
                self.step_count += 1
                for name, ugv in ugvs:
                    if ugv.new_collision is not None:
                        x, y = ugv.new_collision
                        self.events.append(SimEvent(self.time, name, "collision", x, y))
                        ugv.new_collision = None
                if several:
                    self._uav_separation()
                if self.step_count % tick == 0:
                    self._after_tick()
            # physics time = the batch minus the sensors it produced (eager mode)
            sensors = sum(self.timing[k][0] - before[k][0] for k in self.timing if k != "physics")
            self._account("physics", time.perf_counter() - t0 - sensors, n)
            self._cond.notify_all()

    def _account(self, name: str, seconds: float, count: int = 1) -> None:
        total, calls = self.timing[name]
        self.timing[name] = (total + seconds, calls + count)

    def advance_to(self, t: float) -> None:
        """Step until the simulated time reaches ``t`` [s] (paced if real time, unthreaded)."""
        dt = self.config.dt
        n = int(math.ceil(t / dt - 1e-9)) - self.step_count
        if n <= 0:
            return
        if self.realtime_factor is None:
            self.step(n)
            return
        chunk = max(1, int(round(1.0 / 60.0 / dt)))
        while n > 0:
            k = min(chunk, n)
            self.step(k)
            n -= k
            self._wait_wall()

    def _wait_wall(self) -> None:
        factor = self.realtime_factor or 1.0
        now = time.perf_counter()
        if self._pace is None or self._pace[2] != factor or \
                now - self._pace[0] - (self.time - self._pace[1]) / factor > 0.5:
            # (re)anchor on a new factor, and never try to catch up a long stall
            self._pace = (now, self.time, factor)
            return
        due = self._pace[0] + (self.time - self._pace[1]) / factor
        if due > now:
            time.sleep(due - now)

    def enter_branch(self) -> None:
        """One thread more drives robots on this world (a parallel branch of a plan)."""
        with self._cond:
            self._branches += 1

    def leave_branch(self) -> None:
        with self._cond:
            self._branches -= 1
            self._cond.notify_all()

    def wait_turn(self) -> None:
        """A new branch waits until no other branch runs and it is first (headless)."""
        if self._thread is not None:
            return
        with self._cond:
            if self._branches > 1:
                self._sleep_in_step(self.time)

    def sleep(self, duration: float) -> None:
        """What ``Clock.sleep`` does: let ``duration`` [s] pass from now. With several
        branches (headless), the world advances only when every branch sleeps."""
        if not duration > 0:
            return
        target = self.time + duration
        if self._thread is not None:
            with self._cond:
                while self.time < target - 1e-9 and self._thread is not None:
                    self._cond.wait(0.5)
            return
        with self._cond:
            if self._branches > 1:
                self._sleep_in_step(target)
                return
        self.advance_to(target)

    def _sleep_in_step(self, target: float) -> None:
        """Lock-step: one branch runs at a time; when all sleep and none is due, the world
        advances to the earliest wake-up; the due ones then run one by one, in the order of
        their thread names (the dispatcher names them by task), so that every run of a plan
        is the same run."""
        me = threading.current_thread()
        key = (me.name, me.ident or 0)
        self._waiting[key] = target
        self._cond.notify_all()  # a due branch may be waiting for this one to sleep
        try:
            while True:
                running = self._branches - len(self._waiting)
                due = [k for k, t in self._waiting.items() if t <= self.time + 1e-9]
                if running <= 0 and due:
                    if min(due) == key:
                        return  # my turn
                elif running <= 0 and self._waiting:
                    # every branch sleeps and none is due yet: on to the earliest wake-up
                    self.advance_to(min(self._waiting.values()))
                    self._cond.notify_all()
                    continue
                self._cond.wait(0.5)
        finally:
            del self._waiting[key]
            self._cond.notify_all()

    def start(self, realtime_factor: float | None = None) -> None:
        """Run the world in a background thread at ``realtime_factor`` x real time."""
        if self._thread is not None:
            return
        self.realtime_factor = realtime_factor or self.realtime_factor or 1.0
        self._stop.clear()
        self._pace = None
        self._thread = threading.Thread(target=self._run, name="multibot-sim", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        chunk = max(1, int(round(1.0 / 60.0 / self.config.dt)))
        while not self._stop.is_set():
            self.step(chunk)
            self._wait_wall()

    def close(self) -> None:
        """Stop the background thread, if any."""
        thread = self._thread
        if thread is not None:
            self._stop.set()
            thread.join(timeout=2.0)
            with self._cond:
                self._thread = None
                self._cond.notify_all()

    def __enter__(self) -> Simulator:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ sampling
    def _after_tick(self) -> None:
        """Sensor ticks and mode events, every ``_div_tick`` steps (gcd of the divisors)."""
        s = self.step_count
        if s % self._div_est == 0:
            self._estimate()
        if s % self._div_lidar == 0 or s % self._div_cam == 0 or s % self._div_front == 0:
            self._sample(s)
        for name, q in self.quads.items():
            airborne = q.pos[2] > 0.05
            if airborne != self._was_airborne[name]:
                self.events.append(SimEvent(self.time, name, "takeoff" if airborne else "landed",
                                            q.pos[0], q.pos[1]))
                self._was_airborne[name] = airborne
            if not self._battery_warned[name] and self.uav_battery(name) <= 0.0:
                self._battery_warned[name] = True
                self.events.append(SimEvent(self.time, name, "battery_empty", q.pos[0], q.pos[1]))
                if not q.on_ground:
                    q.mode = FlightMode.LANDING

    def _uav_separation(self) -> None:
        """Two UAVs in the air closer than ``UAV_SEPARATION``: a collision (counted once)."""
        items = list(self.quads.items())
        for i, (a, qa) in enumerate(items):
            for b, qb in items[i + 1:]:
                close = qa.pos[2] > 0.05 and qb.pos[2] > 0.05 and math.dist(
                    qa.pos, qb.pos) < UAV_SEPARATION
                if close and (a, b) not in self._close_uavs:
                    self._close_uavs.add((a, b))
                    self.uav_collisions += 1
                    self.uav_contacts[a] += 1
                    self.uav_contacts[b] += 1
                    self.events.append(SimEvent(self.time, a, "collision", qa.pos[0], qa.pos[1]))
                elif not close:
                    self._close_uavs.discard((a, b))

    def _estimate(self) -> None:
        for name in self.quads:
            self._estimate_one(name)
        cfg = self.config
        # wind: mean + gusts (first-order Gauss-Markov, as the Dryden model's low-pass), one
        # field for every UAV
        if cfg.gust > 0:
            g = math.exp(-self._div_est * cfg.dt / cfg.gust_tau)
            gk = math.sqrt(1 - g * g) * cfg.gust
            n = self._rng_wind.standard_normal(2)
            gx, gy = self._gust
            self._gust = (g * gx + gk * float(n[0]), g * gy + gk * float(n[1]))
        for q in self.quads.values():
            q.wind[0], q.wind[1] = cfg.wind[0] + self._gust[0], cfg.wind[1] + self._gust[1]

    def _estimate_one(self, name: str) -> None:
        """A UAV's state estimate: truth + Gauss-Markov error (as an EKF with GPS drifts)."""
        cfg = self.config
        a = math.exp(-self._div_est * cfg.dt / cfg.pose_noise_tau)
        k = math.sqrt(1 - a * a)
        e = self._est_rng[name].standard_normal(7)
        b = self._est_bias[name]
        sig = (cfg.pose_noise, cfg.pose_noise, cfg.pose_noise * 0.5, cfg.yaw_noise)
        for i in range(4):
            b[i] = a * b[i] + k * sig[i] * float(e[i])
        q = self.quads[name]
        pose = Pose(q.pos[0] + b[0], q.pos[1] + b[1], max(q.pos[2] + b[2], 0.0),
                    q.att[0], q.att[1], wrap_angle(q.att[2] + b[3]))
        vn = cfg.velocity_noise
        vel = (q.vel[0] + vn * float(e[4]), q.vel[1] + vn * float(e[5]),
               q.vel[2] + vn * float(e[6]))
        self._est[name] = (self.time, pose, vel)

    def _sample(self, s: int) -> None:
        """Store the poses a sensor due at step ``s`` sees; compute it at once if eager."""
        for name in self.quads:
            if name not in self._est:
                self._estimate_one(name)
        ugvs = self._ugv_poses()
        stamp = s * self.config.dt
        for sensor, div in (("lidar", self._div_lidar), ("camera", self._div_cam),
                            ("front", self._div_front)):
            if s % div:
                continue
            for name in self.quads if sensor == "camera" else self.ugvs:
                if sensor == "camera":
                    q = self.quads[name]
                    own = Pose(q.pos[0], q.pos[1], q.pos[2], q.att[0], q.att[1], q.att[2])
                    est = self._est[name][1]
                else:
                    own, est = ugvs[name], self.ugv_odometry_pose(name)
                self._ticks[(sensor, name)] = (s // div, (stamp, own, ugvs, est))
                if self.config.eager_sensors:
                    self.produce(sensor, name)

    def _ugv_poses(self) -> dict[str, Pose]:
        return {n: Pose(u.x, u.y, 0.0, 0.0, 0.0, u.yaw) for n, u in self.ugvs.items()}

    # ------------------------------------------------------------------ sensors
    def produce(self, sensor: str, robot: str | None = None) -> Any:
        """The output of ``sensor`` on ``robot`` (default: the first of its type) for its
        latest tick (cached per tick)."""
        if robot is None:
            robot = next(iter(self.quads if sensor == "camera" else self.ugvs))
        key = (sensor, robot)
        tick, (stamp, own, ugvs, est) = self._ticks[key]
        cached = self._cache.get(key)
        if cached is not None and cached[0] == tick:
            return cached[1]
        t0 = time.perf_counter()
        rng = self._rng(sensor, robot).at(tick)
        if sensor == "lidar":
            r = self.config.ugv.radius
            others = [(p.x, p.y, r) for n, p in ugvs.items() if n != robot]
            ranges = self.lidar.scan(own.x, own.y, own.yaw, rng, others)
            ranges.setflags(write=False)
            out: Any = (stamp, ranges)
        else:
            cfg = self.config
            info = cfg.camera_info if sensor == "camera" else cfg.front_info
            seen = {n: p for n, p in ugvs.items() if n != robot}
            frame = self._clean_frame(key, own, info, seen)
            if cfg.camera_noise > 0:
                grey = add_grey_noise(frame.grey, cfg.camera_noise, rng)
            else:
                grey = frame.grey.copy()
            grey.setflags(write=False)
            out = CameraImage.from_grey(stamp, grey, info, est, frame.colour)
        self._cache[key] = (tick, out)
        self._account(sensor, time.perf_counter() - t0)
        return out

    def _clean_frame(self, key: tuple[str, str], pose: Pose, info: CameraInfo,
                     ugvs: dict[str, Pose]) -> GreyFrame:
        """The noise-free frame of camera ``key``, rendered from the pose quantised to 1 mm
        and 0.1 mrad (0.03 px at 640 px), so the frame is a pure function of that key and is
        reused, not re-rendered, while nothing in view moves (a landed or hovering UAV, a
        parked UGV). The UGVs enter the key only while they can be in view."""
        q = Pose(round(pose.x, 3), round(pose.y, 3), round(pose.z, 3), round(pose.roll, 4),
                 round(pose.pitch, 4), round(pose.yaw, 4))
        extra, shown = [], []
        for p in ugvs.values():
            p = Pose(round(p.x, 3), round(p.y, 3), round(p.z, 3), 0.0, 0.0, round(p.yaw, 4))
            box = self._ugv_box(p)
            if self._in_view(box[0], q, info):
                extra.append(box)
                shown.append(p)
        frame_key = (q, tuple(shown))
        cached = self._clean.get(key)
        if cached is not None and cached[0] == frame_key:
            return cached[1]
        frame = render_grey(self.world, q, info, extra_boxes=extra, blur=self.config.camera_blur)
        self._clean[key] = (frame_key, frame)
        return frame

    @staticmethod
    def _in_view(box: Box, pose: Pose, info: CameraInfo) -> bool:
        """Whether any part of ``box`` can project into the image (conservative: its bounding
        sphere against the view's four side planes, ``box_may_be_seen``)."""
        return box_may_be_seen(box, pose, info)

    def _ugv_box(self, pose: Pose) -> tuple[Box, tuple[int, int, int]]:
        length, width, height = UGV_BODY
        return Box(pose.x, pose.y, length, width, pose.yaw, height), UGV_COLOUR

    def camera_frame(self, sensor: str, robot: str | None = None) -> Any:
        with self.lock:
            return self.produce(sensor, robot)

    @staticmethod
    def _first(robot: str | None, robots: dict[str, Any]) -> str:
        return robot if robot is not None else next(iter(robots))

    def ugv_odometry_pose(self, robot: str | None = None) -> Pose:
        o = self.ugvs[self._first(robot, self.ugvs)].odo
        return Pose(o[0], o[1], 0.0, 0.0, 0.0, o[2])

    def uav_estimate(self, robot: str | None = None
                     ) -> tuple[float, Pose, tuple[float, float, float]]:
        return self._est[self._first(robot, self.quads)]

    def uav_imu(self, robot: str | None = None) -> Imu:
        """A UAV's IMU sample at the current step (gyro and accelerometer with noise)."""
        with self.lock:
            name = self._first(robot, self.quads)
            q, cfg = self.quads[name], self.config
            e = self._rng("imu", name).at(self.step_count).standard_normal(6)
            r = rotation_world_body(Pose(q.pos[0], q.pos[1], q.pos[2], q.att[0], q.att[1],
                                         q.att[2]))
            f = (q.acc[0], q.acc[1], q.acc[2] + G) if q.armed or not q.on_ground else (0, 0, G)
            body = r.T @ np.asarray(f, float)
            gyro = (float(q.rates[0] + cfg.imu_gyro_noise * e[0]),
                    float(q.rates[1] + cfg.imu_gyro_noise * e[1]),
                    float(q.rates[2] + cfg.imu_gyro_noise * e[2]))
            acc = (float(body[0] + cfg.imu_accel_noise * e[3]),
                   float(body[1] + cfg.imu_accel_noise * e[4]),
                   float(body[2] + cfg.imu_accel_noise * e[5]))
            return Imu(self.time, gyro, acc)

    def uav_battery(self, robot: str | None = None) -> float:
        hover = self.config.quad.mass * 9.81
        q = self.quads[self._first(robot, self.quads)]
        return max(0.0, 1.0 - q.energy / (hover * self.config.uav_endurance))

    def ugv_battery(self, robot: str | None = None) -> float:
        u = self.ugvs[self._first(robot, self.ugvs)]
        return max(0.0, 1.0 - u.distance / (self.config.ugv.speed_max * 0.5
                                             * self.config.ugv_endurance))

    @property
    def collisions(self) -> int:
        """Collision events so far: UGVs against boxes, walls or each other; UAVs too close."""
        return sum(u.collisions for u in self.ugvs.values()) + self.uav_collisions

    # ------------------------------------------------------------------ public views
    def truth(self) -> dict[str, Pose]:
        """Ground-truth poses (for tests, benchmarks and the UIs; never for the robot layer)."""
        with self.lock:
            out = {n: Pose(q.pos[0], q.pos[1], q.pos[2], q.att[0], q.att[1], q.att[2])
                   for n, q in self.quads.items()}
            out.update(self._ugv_poses())
            return out

    def events_since(self, index: int) -> list[dict[str, Any]]:
        """Events from position ``index`` of ``events`` on, as dicts (for UIs that poll)."""
        with self.lock:
            return [{"time": e.time, "robot": e.robot, "kind": e.kind, "x": e.x, "y": e.y}
                    for e in self.events[max(0, index):]]

    def snapshot(self) -> dict[str, Any]:
        """A consistent JSON-able copy of the state, safe to take while another thread steps."""
        with self.lock:
            robots: dict[str, dict[str, Any]] = {}
            for name, q in self.quads.items():
                robots[name] = {
                    "x": q.pos[0], "y": q.pos[1], "z": q.pos[2], "roll": q.att[0],
                    "pitch": q.att[1], "yaw": q.att[2], "vx": q.vel[0], "vy": q.vel[1],
                    "vz": q.vel[2], "mode": q.mode.value, "armed": q.armed,
                    "battery": self.uav_battery(name)}
            for name, u in self.ugvs.items():
                robots[name] = {"x": u.x, "y": u.y, "yaw": u.yaw, "v": u.v, "w": u.w,
                                "collision": u.collision, "collisions": u.collisions,
                                "battery": self.ugv_battery(name)}
            return {
                "time": self.time,
                "realtime_factor": self.realtime_factor,
                "running": self._thread is not None,
                "robots": robots,
                "events": [{"time": e.time, "robot": e.robot, "kind": e.kind, "x": e.x,
                            "y": e.y} for e in self.events[-20:]],
                "event_count": len(self.events),
            }
