"""World description: seeded generation is deterministic and solvable; YAML is checked."""

import hashlib
import math
import re

import pytest

from multibot.domain.errors import ConfigError
from multibot.domain.landmarks import STICKER_SIZE
from multibot.sim.world import Box, Landmark, WorldSpec, from_dict, load_world
from multibot.sim.worldgen import generate_world, reachable

from .conftest import WORLDS


def test_same_seed_gives_byte_identical_world():
    a, b = generate_world(11).to_json(), generate_world(11).to_json()
    assert hashlib.sha256(a.encode()).hexdigest() == hashlib.sha256(b.encode()).hexdigest()
    assert generate_world(12).to_json() != a


def test_to_dict_has_the_contract_keys():
    d = generate_world(0).to_dict()
    assert set(d) == {"arena", "obstacles", "landmarks", "robots"}
    assert d["arena"]["size"] == 20.0
    assert {"x", "y", "w", "h", "yaw"} <= set(d["obstacles"][0])
    assert set(d["landmarks"][0]) == {"number", "x", "y", "yaw"}
    assert set(d["robots"]) == {"uav", "ugv"} and set(d["robots"]["ugv"]) == {"x", "y", "yaw"}


@pytest.mark.parametrize("seed", range(0, 40))
def test_generated_worlds_are_solvable(seed):
    world = generate_world(seed)
    assert sorted(m.number for m in world.landmarks) == list(range(1, 10))
    assert 6 <= len(world.obstacles) <= 10
    diag = STICKER_SIZE * math.sqrt(0.5)
    for m in world.landmarks:
        assert max(abs(m.x), abs(m.y)) + diag < world.half
        assert all(b.distance(m.x, m.y) > diag for b in world.obstacles)  # not under a box
        for o in world.landmarks:
            if o is not m:
                assert math.hypot(m.x - o.x, m.y - o.y) > 2 * diag  # no overlap
    for r in world.robots:
        assert all(b.distance(r.x, r.y) > 1.0 for b in world.obstacles)
    assert all(reachable(world, [(m.x, m.y) for m in world.landmarks], radius=0.6))


def test_reachability_detects_a_fenced_sticker():
    fence = tuple(Box(x, y, w, h) for x, y, w, h in
                  ((3, 0, 0.3, 3), (6, 0, 0.3, 3), (4.5, 1.5, 3.3, 0.3), (4.5, -1.5, 3.3, 0.3)))
    world = WorldSpec(20.0, fence, (Landmark(5, 4.5, 0.0), Landmark(4, -4.0, 4.0)))
    assert reachable(world, [(4.5, 0.0), (-4.0, 4.0)]) == [False, True]


def test_yaml_fixture_round_trips(corridor):
    assert corridor.size == 12.0
    assert corridor.start("ugv").x == -1.0
    assert corridor.landmark(6).yaw == 0.7
    assert from_dict(corridor.to_dict()) == corridor


def test_unknown_key_is_refused_with_a_hint(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("arena: {size: 10}\nobstacles:\n  - {x: 1, y: 1, w: 1, h: 1, yaww: 0.3}\n")
    with pytest.raises(ConfigError, match="did you mean 'yaw'"):
        load_world(bad)


def test_sticker_under_a_box_is_refused():
    data = {"obstacles": [{"x": 0, "y": 0, "w": 2, "h": 2}],
            "landmarks": [{"number": 3, "x": 0.2, "y": 0.1}]}
    with pytest.raises(ConfigError, match="under an obstacle"):
        from_dict(data)


@pytest.mark.parametrize("bad", [{"landmarks": [{"number": 10, "x": 0, "y": 0}]},
                                 {"landmarks": [{"number": 2, "x": 0, "y": 0},
                                                {"number": 2, "x": 3, "y": 0}]},
                                 {"arena": {"size": "big"}},
                                 {"robots": {"ugv": {"x": 50, "y": 0}}}])
def test_bad_worlds_are_refused(bad):
    with pytest.raises(ConfigError):
        from_dict(bad)


def test_missing_file_is_a_config_error():
    with pytest.raises(ConfigError, match="cannot read"):
        load_world(WORLDS / "nope.yaml")


def test_box_distance_and_corners():
    box = Box(1.0, 2.0, 2.0, 1.0, math.pi / 2)
    assert box.distance(1.0, 2.0) == 0.0
    assert box.distance(1.0, 4.0) == pytest.approx(1.0)  # long side now along y
    assert box.distance(3.0, 2.0) == pytest.approx(1.5)
    assert box.corners().shape == (4, 2)


def test_default_starts_scale_with_the_arena():
    world = from_dict({"arena": {"size": 8.0}})
    assert world.start("ugv").x == -3.2 and world.start("uav").y == -2.0


# ---------------------------------------------------------------- fuzz: the world schema
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_ANY = st.recursive(
    st.none() | st.booleans() | st.integers(-(10**400), 10**400)
    | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner,
                                                                 max_size=3),
    max_leaves=8)
_NUMBER = (st.floats(allow_nan=True, allow_infinity=True) | st.integers(-(10**30), 10**30)
           | st.sampled_from([0, -1, 1e308, -1e308, 1e-320, 2.0, 1000.0, 10**6, 10**400]) | _ANY)


def _record(keys):
    return st.dictionaries(st.sampled_from(keys), _NUMBER, max_size=len(keys) + 1)


_WORLD = st.fixed_dictionaries({}, optional={
    "arena": st.fixed_dictionaries({}, optional={"size": _NUMBER}) | _ANY,
    "obstacles": st.lists(_record(["x", "y", "w", "h", "yaw", "height", "z"]), max_size=4)
    | _ANY,
    "landmarks": st.lists(_record(["number", "x", "y", "yaw"]), max_size=4) | _ANY,
    "robots": st.dictionaries(st.sampled_from(["uav", "ugv", "uav1", "", "x" * 40, "1"]),
                              _record(["x", "y", "yaw"]), max_size=3) | _ANY,
    "extra": _ANY,
})


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_WORLD)
def test_any_world_data_is_a_world_or_a_config_error(data):
    try:
        world = from_dict(data)
    except ConfigError as exc:
        assert "\n" not in str(exc) and str(exc)
        return
    for v in (world.size, *(getattr(b, k) for b in world.obstacles for k in
                            ("x", "y", "w", "h", "yaw", "height"))):
        assert math.isfinite(v)
    assert world.size > 0
    for b in world.obstacles:  # every value within its range
        assert max(abs(b.x), abs(b.y)) <= world.half and abs(b.yaw) <= 1000
        assert 0 < b.w <= 2 * world.size and 0 < b.h <= 2 * world.size and 0 < b.height <= 100
    for m in world.landmarks:
        assert abs(m.yaw) <= 1000
    for r in world.robots:
        assert re.fullmatch(r"[a-z][a-z0-9_]{0,31}", r.name) and abs(r.yaw) <= 1000


@settings(max_examples=60, deadline=None)
@given(st.floats(min_value=-1e12, max_value=1e12) | st.sampled_from([1e6, 1e9, 5000.0, 1000.0]))
def test_a_huge_or_tiny_arena_is_refused_or_accepted_never_a_crash(size):
    try:
        world = from_dict({"arena": {"size": size}})
    except ConfigError:
        return
    assert world.size == size
