"""The site decides the arena: bounds, geofence, and what the robot layer sizes from it."""

import pytest

from multibot.core.validate import validate_tasks
from multibot.domain.competency import default_library
from multibot.domain.errors import ConfigError, SafetyError
from multibot.domain.landmarks import LandmarkLibrary
from multibot.domain.site import SIZE_MAX, SIZE_MIN, Site, check_size
from multibot.domain.tasks import Task
from multibot.robots.layer import RobotLayer
from tests.robots.fakes import FakeTeam, FakeWorld


@pytest.mark.parametrize("size", [1000, 0.5, -20, float("nan"), float("inf"), "20", True])
def test_sizes_outside_the_bounds_are_refused_in_one_line(size):
    with pytest.raises(ConfigError) as err:
        check_size(size)
    assert "arena.size" in str(err.value) and "\n" not in str(err.value)


def test_the_bounds_themselves_are_accepted():
    assert check_size(SIZE_MIN) == SIZE_MIN and check_size(int(SIZE_MAX)) == SIZE_MAX
    assert Site(40).half_extent == pytest.approx(19.7)
    with pytest.raises(ConfigError, match="1000 m is outside"):
        Site(1000)


def test_the_robot_layer_takes_geofence_and_map_from_the_site():
    layer = RobotLayer(FakeTeam(FakeWorld()).team(), default_library(), LandmarkLibrary(),
                       site=Site(40.0))
    assert layer.limits.half_extent == pytest.approx(19.7)
    layer.limits.check_point("ugv", 18.0, -19.0)
    with pytest.raises(SafetyError, match="geofence"):
        layer.limits.check_point("ugv", 20.5, 0.0)
    geo = layer.ugv.slam.grid.geometry
    assert geo.x0 == pytest.approx(-20.5) and geo.nx == 410  # the arena and 0.5 m beyond
    assert layer.ugv.goal_blocked((18.0, 18.0)) is None
    assert "outside the arena" in layer.ugv.goal_blocked((20.2, 0.0))


def test_without_a_site_the_layer_keeps_the_paper_arena():
    layer = RobotLayer(FakeTeam(FakeWorld()).team(), default_library(), LandmarkLibrary())
    assert layer.limits.half_extent == pytest.approx(9.7)
    assert layer.ugv.slam.grid.geometry.x0 == pytest.approx(-10.5)


def test_the_language_side_checks_points_against_the_site():
    lib = default_library()
    task = [Task("ugv", "goPosition", {"x": 15, "y": -12})]
    with pytest.raises(Exception, match="outside the arena"):
        validate_tasks(task, lib)
    [code] = validate_tasks(task, lib.for_site(Site(40.0)))
    assert code.params == {"x": 15.0, "y": -12.0}
    assert lib.for_site(Site()) is lib


def test_task_deadlines_grow_with_a_site_beyond_40_m():
    from multibot.robots.missions import handler_for

    cls = handler_for("ugv", "goPosition")
    for size, factor in ((20.0, 1.0), (40.0, 1.0), (200.0, 5.0)):
        layer = RobotLayer(FakeTeam(FakeWorld()).team(), default_library(), LandmarkLibrary(),
                           site=Site(size))
        handler = cls(layer, Task("ugv", "goPosition", {"x": 1.0, "y": 1.0}))
        assert handler.deadline() - layer.now() == pytest.approx(cls.timeout * factor)
