"""``multibot bench missions``: the six tasks and 2-/3-step missions over many seeds.

Each scenario builds the seed's world, runs a fixed task-code plan (no language model: this
measures the robot layer) in the headless simulator and scores it against ground truth, which
only the bench sees: success, mission time against an oracle (landmark known, straight line or
shortest path at maximum speed), landmark position error, UGV collisions, the UGV's map and pose
accuracy, and wall time.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any, TextIO

import numpy as np

from multibot.app.mission import run_plan
from multibot.app.robots import DEFAULT_ROBOTS
from multibot.domain.angles import wrap_angle
from multibot.domain.tasks import Plan, Task
from multibot.robots.control.uav import DEFAULT_TAKEOFF_ALTITUDE
from multibot.robots.interface import Pose, RobotBackend

CLIMB = 1.5  # [m/s] the layer's vertical speed limit (oracle)


# --------------------------------------------------------------------------- oracle
def shortest_ugv_path(world: Any, start: tuple[float, float], goal: tuple[float, float]) -> float:
    """Length [m] of the shortest any-angle path for the UGV disc on the true world."""
    from multibot.robots.planning.theta_star import path_length, theta_star
    from multibot.sim.worldgen import GRID, free_grid

    free = free_grid(world)
    n = free.shape[0]

    def cell(x: float, y: float) -> tuple[int, int]:
        return (min(n - 1, max(0, int((y + world.half) / GRID))),
                min(n - 1, max(0, int((x + world.half) / GRID))))

    s, g = cell(*start), cell(*goal)
    blocked = ~free
    blocked[s] = blocked[g] = False
    cells = theta_star(blocked, s, g)
    if cells is None:
        return math.inf
    pts = [start] + [(-world.half + (c + 0.5) * GRID, -world.half + (r + 0.5) * GRID)
                     for r, c in cells[1:-1]] + [goal]
    return path_length(pts)


# --------------------------------------------------------------------------- scoring
def map_quality(world: Any, truth: dict[str, Pose] | None,
                dispatcher: Any) -> dict[str, float]:
    """UGV map against the true world: precision of occupied cells (within one cell of a true
    surface), agreement over observed cells, and the pose estimate's error (with ``truth``)."""
    nav = dispatcher.layer.ugv
    grid = nav.slam.grid
    g = grid.geometry
    xs = g.x0 + (np.arange(g.nx) + 0.5) * g.resolution
    ys = g.y0 + (np.arange(g.ny) + 0.5) * g.resolution
    xx, yy = np.meshgrid(xs, ys)
    dist = world.half - np.maximum(np.abs(xx), np.abs(yy))  # to the walls (<0 outside)
    for box in world.obstacles:
        dist = np.minimum(dist, box.distance(xx, yy))
    near_surface = np.abs(dist) <= g.resolution * 1.5
    true_occ = dist <= g.resolution * 0.75
    occ, known = grid.occupied(), grid.known()
    inside = (np.abs(xx) < world.half) & (np.abs(yy) < world.half)
    precision = float(near_surface[occ & inside].mean()) if (occ & inside).any() else 1.0
    agree = float((occ == true_occ)[known & inside].mean()) if (known & inside).any() else 1.0
    # IoU of occupied cells against the true surfaces, over the part of the arena observed
    seen = known.copy()
    seen[1:, :] |= known[:-1, :]
    seen[:-1, :] |= known[1:, :]
    seen[:, 1:] |= known[:, :-1]
    seen[:, :-1] |= known[:, 1:]
    surf = (np.abs(dist) <= g.resolution * 0.75) & seen & inside
    mapped = occ & inside
    union = (surf | mapped).sum()
    iou = float((surf & mapped).sum() / union) if union else 1.0
    out = {"map_precision": precision, "map_agreement": agree, "map_iou": iou}
    if truth is not None:
        true, pose = truth["ugv"], nav.pose
        out["pose_error"] = math.hypot(pose.x - true.x, pose.y - true.y)
        out["yaw_error"] = abs(wrap_angle(pose.yaw - true.yaw))
    return out


# --------------------------------------------------------------------------- scenarios
@dataclass(frozen=True)
class Scenario:
    name: str
    build: Callable[[Any, np.random.Generator], tuple[Plan, float, Callable | None]]


def _free_point(world: Any, rng: np.random.Generator) -> tuple[float, float]:
    """A random point the UGV can reach with room to spare."""
    from multibot.sim.worldgen import reachable

    lim = world.half - 1.5
    for _ in range(200):
        x, y = (float(v) for v in np.round(rng.uniform(-lim, lim, 2), 2))
        if all(b.distance(x, y) > 0.9 for b in world.obstacles) and reachable(world, [(x, y)])[0]:
            return x, y
    raise RuntimeError("no free point found")


def _dist(a: Any, b: tuple[float, float]) -> float:
    return math.hypot(a.x - b[0], a.y - b[1])


def _takeoff(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
    alt = float(np.round(rng.uniform(2.0, 8.0), 1))
    return Plan((Task("uav", "takeoff", {"altitude": alt}),)), alt / CLIMB, None


def _goto_point(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
    lim = world.half - 2.0
    x, y = (float(v) for v in np.round(rng.uniform(-lim, lim, 2), 2))
    z = float(np.round(rng.uniform(3.0, 6.0), 1))
    s = world.start("uav")
    oracle = z / CLIMB + math.hypot(x - s.x, y - s.y) / 4.0
    return Plan((Task("uav", "goToPoint", {"x": x, "y": y, "z": z}),)), oracle, None


def _search(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
    mark = world.landmarks[int(rng.integers(len(world.landmarks)))]
    s = world.start("uav")
    oracle = DEFAULT_TAKEOFF_ALTITUDE / CLIMB + math.hypot(mark.x - s.x, mark.y - s.y) / 4.0
    return Plan((Task("uav", "searchNum", {"number": mark.number}),)), oracle, None


def _go_position(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
    x, y = _free_point(world, rng)
    s = world.start("ugv")
    oracle = shortest_ugv_path(world, (s.x, s.y), (x, y)) / 1.5
    return Plan((Task("ugv", "goPosition", {"x": x, "y": y}),)), oracle, None


def _go_uav_loc(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
    x, y = _free_point(world, rng)
    su, sg = world.start("uav"), world.start("ugv")
    fly = DEFAULT_TAKEOFF_ALTITUDE / CLIMB + math.hypot(x - su.x, y - su.y) / 4.0
    drive = shortest_ugv_path(world, (sg.x, sg.y), (x, y)) / 1.5
    plan = Plan((Task("uav", "goToPoint", {"x": x, "y": y}), Task("ugv", "goToUavLoc", {})))
    return plan, fly + drive, None


def _go_num(world: Any, rng: np.random.Generator) -> tuple[Plan, float, Callable]:
    mark = world.landmarks[int(rng.integers(len(world.landmarks)))]
    s = world.start("ugv")
    oracle = shortest_ugv_path(world, (s.x, s.y), (mark.x, mark.y)) / 1.5

    def setup(robots: Any, dispatcher: Any) -> None:  # "found earlier": the library knows it
        dispatcher.landmarks.add(mark.number, mark.x, mark.y, "bench")

    return Plan((Task("ugv", "goToNum", {"number": mark.number}),)), oracle, setup


def _mission(steps: int, then: str = "goToUavLoc"
             ) -> Callable[[Any, np.random.Generator], tuple[Plan, float, None]]:
    def build(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
        mark = world.landmarks[int(rng.integers(len(world.landmarks)))]
        su, sg = world.start("uav"), world.start("ugv")
        fly = DEFAULT_TAKEOFF_ALTITUDE / CLIMB + math.hypot(mark.x - su.x, mark.y - su.y) / 4.0
        drive = shortest_ugv_path(world, (sg.x, sg.y), (mark.x, mark.y)) / 1.5
        params = {"number": mark.number} if then == "goToNum" else {}
        tasks = [Task("uav", "searchNum", {"number": mark.number}), Task("ugv", then, params)]
        if steps == 3:
            tasks[1] = Task("ugv", "goToNum", {"number": mark.number})
            tasks.insert(0, Task("uav", "takeoff", {"altitude": 5.0}))
            fly += (5.0 - DEFAULT_TAKEOFF_ALTITUDE) / CLIMB
        return Plan(tuple(tasks)), fly + drive, None

    return build


# --------------------------------------------------------------------------- fleets
def _fly(world: Any, robot: str, to: Any) -> float:
    s = world.start(robot)
    return DEFAULT_TAKEOFF_ALTITUDE / CLIMB + math.hypot(to.x - s.x, to.y - s.y) / 4.0


def _two_marks(world: Any, rng: np.random.Generator) -> tuple[Any, Any]:
    i, j = rng.choice(len(world.landmarks), size=2, replace=False)
    return world.landmarks[int(i)], world.landmarks[int(j)]


def _fleet_two_digits(parallel: bool) -> Callable[[Any, np.random.Generator],
                                                   tuple[Plan, float, None]]:
    """Two digits: uav1 and uav2 at the same time, or uav1 one after the other (the same
    digits for the same seed: the time ratio of the two scenarios is the gain)."""
    def build(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
        a, b = _two_marks(world, rng)
        if parallel:
            plan = Plan((Task("uav1", "searchNum", {"number": a.number}),
                         Task("uav2", "searchNum", {"number": b.number}, after=())))
            return plan, max(_fly(world, "uav1", a), _fly(world, "uav2", b)), None
        plan = Plan((Task("uav1", "searchNum", {"number": a.number}),
                     Task("uav1", "searchNum", {"number": b.number})))
        return plan, _fly(world, "uav1", a) + math.hypot(a.x - b.x, a.y - b.y) / 4.0, None

    return build


def _fleet_one_digit(shared: bool) -> Callable[[Any, np.random.Generator],
                                                tuple[Plan, float, None]]:
    """One digit: both UAVs searching it together (the area split), or uav1 alone."""
    def build(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
        a, _ = _two_marks(world, rng)
        tasks = [Task("uav1", "searchNum", {"number": a.number})]
        oracle = _fly(world, "uav1", a)
        if shared:
            tasks.append(Task("uav2", "searchNum", {"number": a.number}, after=()))
            oracle = min(oracle, _fly(world, "uav2", a))
        return Plan(tuple(tasks)), oracle, None

    return build


def _fleet_two_ugvs(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
    """Two UAVs find two digits at once, each UGV drives to one as soon as it is found."""
    a, b = _two_marks(world, rng)
    plan = Plan((Task("uav1", "searchNum", {"number": a.number}),
                 Task("uav2", "searchNum", {"number": b.number}, after=()),
                 Task("ugv1", "goToNum", {"number": a.number}, after=(0,)),
                 Task("ugv2", "goToNum", {"number": b.number}, after=(1,))))
    s1, s2 = world.start("ugv1"), world.start("ugv2")
    oracle = max(_fly(world, "uav1", a) + shortest_ugv_path(world, (s1.x, s1.y), (a.x, a.y)) / 1.5,
                 _fly(world, "uav2", b) + shortest_ugv_path(world, (s2.x, s2.y), (b.x, b.y)) / 1.5)
    return plan, oracle, None


def _fleet_any_uav(world: Any, rng: np.random.Generator) -> tuple[Plan, float, None]:
    """A point for "a drone": the core picks the UAV (the nearer one)."""
    x, y = _free_point(world, rng)
    goal = Pose(x, y)
    oracle = min(_fly(world, n.name, goal) for n in world.robots if n.name.startswith("uav"))
    return Plan((Task("uav", "goToPoint", {"x": x, "y": y}),)), oracle, None


# the fleet's scenarios (``--fleet``; at least two UAVs and two UGVs), all drawing their digits
# from one stream per seed, so that paired scenarios use the same digits
FLEET_SCENARIOS = (
    Scenario("fleet_two_digits_in_parallel", _fleet_two_digits(True)),
    Scenario("fleet_two_digits_in_sequence", _fleet_two_digits(False)),
    Scenario("fleet_one_digit_two_uavs_split", _fleet_one_digit(True)),
    Scenario("fleet_one_digit_one_uav", _fleet_one_digit(False)),
    Scenario("fleet_two_ugvs_to_two_digits", _fleet_two_ugvs),
    Scenario("fleet_any_uav_allocated", _fleet_any_uav),
)
RATIOS = (("two digits: in parallel / in sequence", "fleet_two_digits_in_parallel",
           "fleet_two_digits_in_sequence"),
          ("one digit: two UAVs splitting the area / one UAV", "fleet_one_digit_two_uavs_split",
           "fleet_one_digit_one_uav"))
FLEET_STREAM = 1000  # the random stream key of every fleet scenario (with the seed)

SCENARIOS = (
    Scenario("takeoff", _takeoff),
    Scenario("goToPoint", _goto_point),
    Scenario("searchNum", _search),
    Scenario("goPosition", _go_position),
    Scenario("goToUavLoc", _go_uav_loc),
    Scenario("goToNum", _go_num),
    Scenario("mission2_search_then_below_uav", _mission(2)),
    Scenario("mission3_takeoff_search_then_goToNum", _mission(3)),
    # the paper's two-step mission as the operator says it: "the UAV searches for N, then the
    # UGV goes to N" (appended: each scenario's random stream is keyed by its index)
    Scenario("mission2_search_then_goToNum", _mission(2, "goToNum")),
)


def _timed_planning(setup: Callable | None, times: list[float]) -> Callable[[Any, Any], None]:
    """``setup``, and the UGV navigator's planning calls timed into ``times`` [s] (CPU time of
    the costmap and Lazy Theta* on the map the UGV has built by then)."""
    def wrapped(robots: RobotBackend, dispatcher: Any) -> None:
        for nav in dispatcher.layer.navigators.values():
            nav._plan = _timed(nav._plan, times)
        if setup is not None:
            setup(robots, dispatcher)

    return wrapped


def _timed(inner: Callable[[], Any], times: list[float]) -> Callable[[], Any]:
    def timed_plan() -> Any:
        t0 = time.process_time()
        try:
            return inner()
        finally:
            times.append(time.process_time() - t0)

    return timed_plan


def _score(plan: Plan, world: Any,
           plan_times: list[float]) -> Callable[[RobotBackend, Any], dict[str, Any]]:
    def score(robots: RobotBackend, dispatcher: Any) -> dict[str, Any]:
        out: dict[str, Any] = {"plan_seconds": list(plan_times)}
        if any(t.robot == "ugv" for t in plan.tasks):
            out.update(map_quality(world, robots.truth(), dispatcher))
        errors = []
        for t in plan.tasks:
            if t.task == "searchNum":
                mark = dispatcher.landmarks.get(int(t.params["number"]))
                if mark is not None:
                    true = world.landmark(int(t.params["number"]))
                    errors.append(math.hypot(mark.x - true.x, mark.y - true.y))
        if errors:
            out["landmark_error"] = max(errors)
        return out

    return score


def run_benchmark(seeds: Iterable[int], *, only: str | None = None,
                  progress: TextIO | None = None, model: str | None = None,
                  arena: float | None = None, boxes: tuple[int, int] | None = None,
                  robots: str = DEFAULT_ROBOTS,
                  fleet: dict[str, int] | None = None) -> dict[str, Any]:
    """Every scenario on every seed; per-scenario aggregates (see module docstring). With
    ``fleet`` (robots per type, at least two of each), the fleet's scenarios instead.
    ``model``: a digit model file other than the packaged one; ``arena`` [m] and ``boxes``
    (min, max): the generated worlds' size and box count (default 20 m, the default density);
    ``robots``: the backend."""
    from multibot.sim.world import DEFAULT_ARENA
    from multibot.sim.worldgen import generate_world

    size = DEFAULT_ARENA if arena is None else arena

    detector = None
    if model is not None:
        from multibot.robots.perception import DigitDetector

        detector = DigitDetector(model)
    names = None if not only else {n.strip() for n in only.split(",")}
    seeds = list(seeds)
    report: dict[str, Any] = {"seeds": len(seeds), "arena": size, "scenarios": {}}
    if fleet is not None:
        report["fleet"] = dict(fleet)
    scenarios = FLEET_SCENARIOS if fleet is not None else SCENARIOS
    for k, sc in enumerate(scenarios):
        if names is not None and sc.name not in names:
            continue
        rows = []
        for seed in seeds:
            world = generate_world(seed, size=size, obstacles=boxes, fleet=fleet)
            stream = FLEET_STREAM if fleet is not None else k
            plan, oracle, setup = sc.build(world, np.random.default_rng([seed, stream]))
            plan_times: list[float] = []
            out = run_plan(plan, world, seed=seed, robots=robots,
                           setup=_timed_planning(setup, plan_times),
                           score=_score(plan, world, plan_times), detector=detector)
            rows.append({"seed": seed, "success": out.success, "reason": out.reason,
                         "sim_seconds": out.sim_seconds, "oracle_seconds": oracle,
                         "wall_seconds": out.wall_seconds, "collisions": out.collisions,
                         **out.extra})
            if progress is not None:
                flag = "ok  " if out.success else "FAIL"
                progress.write(f"{sc.name:40s} seed {seed:4d} {flag} {out.sim_seconds:6.1f} s "
                               f"(oracle {oracle:5.1f}) wall {out.wall_seconds:5.2f} s "
                               f"cpu {out.extra['cpu_seconds']:5.2f} s"
                               f"{f' COLLISIONS {out.collisions}' if out.collisions else ''} "
                               f"{out.reason}\n")
                progress.flush()
        report["scenarios"][sc.name] = _aggregate(rows)
    ratios = time_ratios(report["scenarios"])
    if ratios:
        report["time_ratios"] = ratios
    return report


def time_ratios(scenarios: dict[str, Any]) -> dict[str, float]:
    """Mean time of each ``RATIOS`` pair's faster scenario over its slower one, where both ran."""
    ratios = {}
    for label, fast, slow in RATIOS:
        a, b = scenarios.get(fast), scenarios.get(slow)
        if a and b and a["sim_seconds_mean"] and b["sim_seconds_mean"]:
            ratios[label] = round(a["sim_seconds_mean"] / b["sim_seconds_mean"], 3)
    return ratios


def _mean(xs: list[float]) -> float | None:
    return round(float(np.mean(xs)), 4) if xs else None


def _aggregate(rows: list[dict[str, Any]]) -> dict[str, Any]:
    ok = [r for r in rows if r["success"]]
    agg: dict[str, Any] = {
        "runs": len(rows),
        "success_rate": round(len(ok) / len(rows), 4) if rows else 0.0,
        "sim_seconds_mean": _mean([r["sim_seconds"] for r in ok]),
        "oracle_seconds_mean": _mean([r["oracle_seconds"] for r in ok]),
        "time_over_oracle_mean": _mean([r["sim_seconds"] / r["oracle_seconds"] for r in ok
                                        if r["oracle_seconds"] > 0]),
        "collisions": int(sum(r["collisions"] for r in rows)),
        "wall_seconds_mean": _mean([r["wall_seconds"] for r in rows]),
        "wall_seconds_max": round(max(r["wall_seconds"] for r in rows), 3) if rows else None,
        "cpu_seconds_mean": _mean([r["cpu_seconds"] for r in rows]),
        "cpu_seconds_max": round(max(r["cpu_seconds"] for r in rows), 3) if rows else None,
    }
    plans = [t for r in rows for t in r.get("plan_seconds", [])]
    if plans:
        agg["plans"] = len(plans)
        agg["plan_ms_median"] = round(1e3 * float(np.median(plans)), 2)
        agg["plan_ms_p95"] = round(1e3 * float(np.percentile(plans, 95)), 2)
        agg["plan_ms_max"] = round(1e3 * max(plans), 2)
    for key in ("landmark_error", "map_precision", "map_agreement", "map_iou", "pose_error",
                "yaw_error"):
        vals = [r[key] for r in rows if key in r]
        if vals:
            agg[f"{key}_mean"] = _mean(vals)
            agg[f"{key}_max"] = round(float(max(vals)), 4)
    agg["failures"] = [{"seed": r["seed"], "reason": r["reason"]} for r in rows
                       if not r["success"]][:10]
    return agg


def format_report(report: dict[str, Any]) -> str:
    fleet = report.get("fleet")
    crew = f", fleet {','.join(f'{k}={v}' for k, v in fleet.items())}" if fleet else ""
    lines = [f"bench missions: {report['seeds']} seeds per scenario, "
             f"{report.get('arena', 20.0):g} m arena{crew}",
             f"{'scenario':40s} {'success':>8s} {'time':>7s} {'oracle':>7s} {'ratio':>6s} "
             f"{'lm err':>7s} {'lm max':>7s} {'coll':>5s} {'wall':>6s} {'wallmax':>7s} {'cpu':>6s} "
             f"{'cpumax':>6s} {'plan ms':>7s} {'p95':>6s}"]
    for name, a in report["scenarios"].items():
        def f(v: Any, spec: str = ".2f") -> str:
            return "-" if v is None else format(v, spec)
        lines.append(f"{name:40s} {a['success_rate']:8.1%} {f(a['sim_seconds_mean'], '.1f'):>7s} "
                     f"{f(a['oracle_seconds_mean'], '.1f'):>7s} "
                     f"{f(a['time_over_oracle_mean']):>6s} "
                     f"{f(a.get('landmark_error_mean'), '.3f'):>7s} "
                     f"{f(a.get('landmark_error_max'), '.3f'):>7s} {a['collisions']:5d} "
                     f"{f(a['wall_seconds_mean']):>6s} {f(a['wall_seconds_max']):>7s} "
                     f"{f(a['cpu_seconds_mean']):>6s} {f(a['cpu_seconds_max']):>6s} "
                     f"{f(a.get('plan_ms_median'), '.1f'):>7s} "
                     f"{f(a.get('plan_ms_p95'), '.1f'):>6s}")
        for fail in a["failures"]:
            lines.append(f"    seed {fail['seed']}: {fail['reason']}")
    for label, ratio in report.get("time_ratios", {}).items():
        lines.append(f"time ratio, {label}: {ratio:.2f} (mean times)")
    return "\n".join(lines)
