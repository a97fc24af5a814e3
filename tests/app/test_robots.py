"""The robot backends registry and ``open_robots``: the one wiring point."""

import json

import pytest

from multibot.app import robots as registry
from multibot.app.robots import open_robots, robot_backend, robot_backend_names
from multibot.cli import main
from multibot.domain.errors import ConfigError
from multibot.robots.interface import RobotBackend, UavDriver, UgvDriver
from multibot.sim.worldgen import generate_world


def test_sim_is_built_in():
    assert "sim" in robot_backend_names()


def test_open_sim_gives_a_team_and_ground_truth():
    world = generate_world(3)
    with open_robots("sim", world, seed=3) as robots:
        assert isinstance(robots, RobotBackend)
        assert isinstance(robots.team.uav, UavDriver) and isinstance(robots.team.ugv, UgvDriver)
        truth = robots.truth()
        assert truth is not None and set(truth) == {"uav", "ugv"}
        start = world.start("ugv")
        assert (truth["ugv"].x, truth["ugv"].y) == pytest.approx((start.x, start.y))
        t0 = robots.team.clock.now()
        robots.team.clock.sleep(0.5)
        assert robots.team.clock.now() == pytest.approx(t0 + 0.5)


def test_unknown_backend_names_the_registered_ones():
    with pytest.raises(ConfigError, match=r"unknown robot backend 'gazebo'; registered: .*sim"):
        robot_backend("gazebo")


def test_a_registered_backend_is_imported_only_when_opened(monkeypatch):
    monkeypatch.setitem(registry.ROBOT_BACKENDS, "absent", "multibot.no_such_module:Robots")
    assert "absent" in robot_backend_names()
    with pytest.raises(ModuleNotFoundError):
        robot_backend("absent")


@pytest.mark.parametrize("argv", [
    ["run", "--plan-json", '{"tasks": []}', "--robots", "gazebo"],
    ["bench", "missions", "--seeds", "1", "--robots", "gazebo"],
    ["serve", "--robots", "gazebo"],
    ["console", "--no-web", "--robots", "gazebo"],
])
def test_unknown_robots_option_is_a_one_line_error(argv, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2  # a bad argument: one line, exit code 2
    out = capsys.readouterr()
    assert out.out == ""
    assert out.err.strip() == ("multibot: error: unknown robot backend 'gazebo'; "
                               "registered: ros2, sim")


def test_run_on_the_named_backend(capsys):
    plan = {"tasks": [{"robot": "uav", "task": "takeoff", "params": {"altitude": 2}}]}
    code = main(["run", "--plan-json", json.dumps(plan), "--seed", "1", "--json",
                 "--robots", "sim"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["success"]
    assert out["final"]["uav"]["z"] == pytest.approx(2.0, abs=0.2)
