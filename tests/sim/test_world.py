"""World description: seeded generation is deterministic and solvable; YAML is checked."""

import hashlib
import math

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
