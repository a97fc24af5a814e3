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
"""

from __future__ import annotations

import math
import threading
import time
from typing import Any

import numpy as np

from multibot.domain.angles import wrap_angle
from multibot.robots.camera import project, rotation_world_body
from multibot.robots.interface import CameraImage, CameraInfo, FlightMode, Imu, Pose
from multibot.sim.camera import add_noise, render
from multibot.sim.config import STREAM, UGV_BODY, UGV_COLOUR, SimConfig, SimEvent, TickRng
from multibot.sim.lidar import Lidar
from multibot.sim.quadrotor import Quadrotor
from multibot.sim.ugv import Ugv
from multibot.sim.world import Box, WorldSpec
from multibot.sim.worldgen import generate_world

__all__ = ["SimConfig", "SimEvent", "Simulator", "TickRng"]

G = 9.81  # [m/s^2]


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
        self._rng_est = np.random.default_rng(seeds[STREAM["uav_est"]])
        self._rng_wind = np.random.default_rng(seeds[len(STREAM)])
        self._tick_rng = {name: TickRng(self.seed, STREAM[name])
                          for name in ("lidar", "camera", "front", "imu")}
        s_uav, s_ugv = world.start("uav"), world.start("ugv")
        self.quad = Quadrotor(s_uav.x, s_uav.y, s_uav.yaw, cfg.quad)
        self.ugv = Ugv(world, s_ugv.x, s_ugv.y, s_ugv.yaw,
                       np.random.default_rng(seeds[STREAM["ugv"]]), cfg.ugv)
        self.lidar = Lidar(world, cfg.lidar)
        self._div_est = cfg.divisor(cfg.estimator_rate)
        self._div_cam = cfg.divisor(cfg.camera_rate)
        self._div_front = cfg.divisor(cfg.front_camera_rate)
        self._div_lidar = cfg.divisor(cfg.lidar.rate)
        self._div_tick = math.gcd(self._div_est, self._div_cam, self._div_front, self._div_lidar)
        self._est_bias = [0.0, 0.0, 0.0, 0.0]  # x, y, z, yaw
        self._gust = (0.0, 0.0)  # [m/s]
        self._est: tuple[float, Pose, tuple[float, float, float]] | None = None
        self._ticks: dict[str, tuple[int, Any]] = {}
        # [s] spent and count, per part: physics steps and each sensor produced (benchmarks)
        self.timing: dict[str, tuple[float, int]] = {
            k: (0.0, 0) for k in ("physics", "lidar", "camera", "front")}
        self._cache: dict[str, tuple[int, Any]] = {}
        self._clean: dict[str, tuple[Any, np.ndarray]] = {}
        self._was_airborne = False
        self._battery_warned = False
        self._sample(0)
        self._thread: threading.Thread | None = None
        self._stop = threading.Event()
        self._pace: tuple[float, float, float] | None = None  # (wall, sim, factor) anchor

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
            quad_step, ugv, tick = self.quad.step, self.ugv, self._div_tick
            for _ in range(n):
                quad_step(dt)
                ugv.step(dt)
                self.step_count += 1
                if ugv.new_collision is not None:
                    x, y = ugv.new_collision
                    self.events.append(SimEvent(self.time, "ugv", "collision", x, y))
                    ugv.new_collision = None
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

    def sleep(self, duration: float) -> None:
        """What ``Clock.sleep`` does: let ``duration`` [s] pass from now."""
        if not duration > 0:
            return
        target = self.time + duration
        if self._thread is not None:
            with self._cond:
                while self.time < target - 1e-9 and self._thread is not None:
                    self._cond.wait(0.5)
            return
        self.advance_to(target)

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
        q = self.quad
        airborne = q.pos[2] > 0.05
        if airborne != self._was_airborne:
            self.events.append(SimEvent(self.time, "uav", "takeoff" if airborne else "landed",
                                        q.pos[0], q.pos[1]))
            self._was_airborne = airborne
        if not self._battery_warned and self.uav_battery() <= 0.0:
            self._battery_warned = True
            self.events.append(SimEvent(self.time, "uav", "battery_empty", q.pos[0], q.pos[1]))
            if not q.on_ground:
                q.mode = FlightMode.LANDING

    def _estimate(self) -> None:
        """The UAV's state estimate: truth + Gauss-Markov error (as an EKF with GPS drifts)."""
        cfg = self.config
        a = math.exp(-self._div_est * cfg.dt / cfg.pose_noise_tau)
        k = math.sqrt(1 - a * a)
        e = self._rng_est.standard_normal(7)
        b = self._est_bias
        sig = (cfg.pose_noise, cfg.pose_noise, cfg.pose_noise * 0.5, cfg.yaw_noise)
        for i in range(4):
            b[i] = a * b[i] + k * sig[i] * float(e[i])
        q = self.quad
        pose = Pose(q.pos[0] + b[0], q.pos[1] + b[1], max(q.pos[2] + b[2], 0.0),
                    q.att[0], q.att[1], wrap_angle(q.att[2] + b[3]))
        vn = cfg.velocity_noise
        vel = tuple(q.vel[i] + vn * float(e[4 + i]) for i in range(3))
        self._est = (self.time, pose, vel)  # type: ignore[assignment]
        # wind: mean + gusts (first-order Gauss-Markov, as the Dryden model's low-pass)
        if cfg.gust > 0:
            g = math.exp(-self._div_est * cfg.dt / cfg.gust_tau)
            gk = math.sqrt(1 - g * g) * cfg.gust
            n = self._rng_wind.standard_normal(2)
            gx, gy = self._gust
            self._gust = (g * gx + gk * float(n[0]), g * gy + gk * float(n[1]))
        q.wind[0], q.wind[1] = cfg.wind[0] + self._gust[0], cfg.wind[1] + self._gust[1]

    def _sample(self, s: int) -> None:
        """Store the poses a sensor due at step ``s`` sees; compute it at once if eager."""
        q, u = self.quad, self.ugv
        uav_true = Pose(q.pos[0], q.pos[1], q.pos[2], q.att[0], q.att[1], q.att[2])
        ugv_true = Pose(u.x, u.y, 0.0, 0.0, 0.0, u.yaw)
        if self._est is None:
            self._estimate()
        assert self._est is not None
        for name, div in (("lidar", self._div_lidar), ("camera", self._div_cam),
                          ("front", self._div_front)):
            if s % div == 0:
                est = self._est[1] if name == "camera" else self.ugv_odometry_pose()
                self._ticks[name] = (s // div, (s * self.config.dt, uav_true, ugv_true, est))
                if self.config.eager_sensors:
                    self.produce(name)

    # ------------------------------------------------------------------ sensors
    def produce(self, name: str) -> Any:
        """The sensor output of ``name`` for its latest tick (cached per tick)."""
        tick, (stamp, uav_true, ugv_true, est) = self._ticks[name]
        cached = self._cache.get(name)
        if cached is not None and cached[0] == tick:
            return cached[1]
        t0 = time.perf_counter()
        rng = self._tick_rng[name].at(tick)
        if name == "lidar":
            ranges = self.lidar.scan(ugv_true.x, ugv_true.y, ugv_true.yaw, rng)
            ranges.setflags(write=False)
            out: Any = (stamp, ranges)
        else:
            cfg = self.config
            if name == "camera":
                pose, info = uav_true, cfg.camera_info
            else:
                pose, info = ugv_true, cfg.front_info
            img = self._clean_frame(name, pose, info, ugv_true if name == "camera" else None)
            if cfg.camera_noise > 0:
                img = add_noise(img, cfg.camera_noise, rng)
            else:
                img = img.copy()
            img.setflags(write=False)
            out = CameraImage(stamp, img, info, est)
        self._cache[name] = (tick, out)
        self._account(name, time.perf_counter() - t0)
        return out

    def _clean_frame(self, name: str, pose: Pose, info: CameraInfo,
                     ugv: Pose | None) -> np.ndarray:
        """The noise-free frame of camera ``name``, rendered from the pose quantised to 1 mm
        and 0.1 mrad (0.03 px at 640 px), so the frame is a pure function of that key and is
        reused, not re-rendered, while nothing in view moves (a landed or hovering UAV, a
        parked UGV). The UGV enters the key only while it can be in view."""
        q = Pose(round(pose.x, 3), round(pose.y, 3), round(pose.z, 3), round(pose.roll, 4),
                 round(pose.pitch, 4), round(pose.yaw, 4))
        extra = []
        if ugv is not None:
            ugv = Pose(round(ugv.x, 3), round(ugv.y, 3), round(ugv.z, 3), 0.0, 0.0,
                       round(ugv.yaw, 4))
            box = self._ugv_box(ugv)
            if self._in_view(box[0], q, info):
                extra = [box]
            else:
                ugv = None
        key = (q, ugv)
        cached = self._clean.get(name)
        if cached is not None and cached[0] == key:
            return cached[1]
        img = render(self.world, q, info, extra_boxes=extra, blur=self.config.camera_blur)
        self._clean[name] = (key, img)
        return img

    @staticmethod
    def _in_view(box: Box, pose: Pose, info: CameraInfo) -> bool:
        """Whether any part of ``box`` can project into the image (conservative)."""
        base = box.corners()
        pts = np.vstack([np.column_stack([base, np.zeros(4)]),
                         np.column_stack([base, np.full(4, box.height)])])
        uv, z = project(pts, info, pose)
        if (z <= 0.05).any():
            return True
        return not ((uv[:, 0] < -2).all() or (uv[:, 0] > info.width + 2).all() or
                    (uv[:, 1] < -2).all() or (uv[:, 1] > info.height + 2).all())

    def _ugv_box(self, pose: Pose) -> tuple[Box, tuple[int, int, int]]:
        length, width, height = UGV_BODY
        return Box(pose.x, pose.y, length, width, pose.yaw, height), UGV_COLOUR

    def camera_frame(self, name: str) -> Any:
        with self.lock:
            return self.produce(name)

    def ugv_odometry_pose(self) -> Pose:
        o = self.ugv.odo
        return Pose(o[0], o[1], 0.0, 0.0, 0.0, o[2])

    def uav_estimate(self) -> tuple[float, Pose, tuple[float, float, float]]:
        assert self._est is not None
        return self._est

    def uav_imu(self) -> Imu:
        """The UAV's IMU sample at the current step (gyro and accelerometer with noise)."""
        with self.lock:
            q, cfg = self.quad, self.config
            e = self._tick_rng["imu"].at(self.step_count).standard_normal(6)
            r = rotation_world_body(self.truth()["uav"])
            f = (q.acc[0], q.acc[1], q.acc[2] + G) if q.armed or not q.on_ground else (0, 0, G)
            body = r.T @ np.asarray(f, float)
            gyro = (float(q.rates[0] + cfg.imu_gyro_noise * e[0]),
                    float(q.rates[1] + cfg.imu_gyro_noise * e[1]),
                    float(q.rates[2] + cfg.imu_gyro_noise * e[2]))
            acc = (float(body[0] + cfg.imu_accel_noise * e[3]),
                   float(body[1] + cfg.imu_accel_noise * e[4]),
                   float(body[2] + cfg.imu_accel_noise * e[5]))
            return Imu(self.time, gyro, acc)

    def uav_battery(self) -> float:
        hover = self.config.quad.mass * 9.81
        return max(0.0, 1.0 - self.quad.energy / (hover * self.config.uav_endurance))

    def ugv_battery(self) -> float:
        return max(0.0, 1.0 - self.ugv.distance / (self.config.ugv.speed_max * 0.5
                                                    * self.config.ugv_endurance))

    # ------------------------------------------------------------------ public views
    def truth(self) -> dict[str, Pose]:
        """Ground-truth poses (for tests, benchmarks and the UIs; never for the robot layer)."""
        with self.lock:
            q, u = self.quad, self.ugv
            return {"uav": Pose(q.pos[0], q.pos[1], q.pos[2], q.att[0], q.att[1], q.att[2]),
                    "ugv": Pose(u.x, u.y, 0.0, 0.0, 0.0, u.yaw)}

    def events_since(self, index: int) -> list[dict[str, Any]]:
        """Events from position ``index`` of ``events`` on, as dicts (for UIs that poll)."""
        with self.lock:
            return [{"time": e.time, "robot": e.robot, "kind": e.kind, "x": e.x, "y": e.y}
                    for e in self.events[max(0, index):]]

    def snapshot(self) -> dict[str, Any]:
        """A consistent JSON-able copy of the state, safe to take while another thread steps."""
        with self.lock:
            q, u = self.quad, self.ugv
            return {
                "time": self.time,
                "realtime_factor": self.realtime_factor,
                "running": self._thread is not None,
                "robots": {
                    "uav": {"x": q.pos[0], "y": q.pos[1], "z": q.pos[2], "roll": q.att[0],
                            "pitch": q.att[1], "yaw": q.att[2], "vx": q.vel[0], "vy": q.vel[1],
                            "vz": q.vel[2], "mode": q.mode.value, "armed": q.armed,
                            "battery": self.uav_battery()},
                    "ugv": {"x": u.x, "y": u.y, "yaw": u.yaw, "v": u.v, "w": u.w,
                            "collision": u.collision, "collisions": u.collisions,
                            "battery": self.ugv_battery()},
                },
                "events": [{"time": e.time, "robot": e.robot, "kind": e.kind, "x": e.x,
                            "y": e.y} for e in self.events[-20:]],
                "event_count": len(self.events),
            }
