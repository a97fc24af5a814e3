"""The team shape: named drivers, ``uav``/``ugv`` for the only robot of a kind."""

import pytest

from multibot.robots.interface import RobotTeam
from tests.robots.fakes import FakeTeam, FakeWorld


def _drivers():
    fake = FakeTeam(FakeWorld())
    return fake.clock, fake.uav, fake.ugv


def test_two_robot_team_has_uav_and_ugv_properties():
    clock, uav, ugv = _drivers()
    team = RobotTeam(clock, {"uav": uav, "ugv": ugv})
    assert team.uav is uav and team.ugv is ugv
    assert team.uavs() == {"uav": uav} and team.ugvs() == {"ugv": ugv}


def test_each_driver_knows_its_name():
    clock, uav, ugv = _drivers()
    RobotTeam(clock, {"uav1": uav, "ugv1": ugv})
    assert (uav.name, ugv.name) == ("uav1", "ugv1")


def test_several_of_a_kind_need_a_name():
    clock, uav, ugv = _drivers()
    _, uav2, _ = _drivers()
    team = RobotTeam(clock, {"uav1": uav, "uav2": uav2, "ugv": ugv})
    assert list(team.uavs()) == ["uav1", "uav2"]
    with pytest.raises(LookupError, match="2 UAVs"):
        _ = team.uav
    assert team.ugv is ugv


def test_a_team_without_a_ugv_says_so():
    clock, uav, _ = _drivers()
    with pytest.raises(LookupError, match="0 UGVs"):
        _ = RobotTeam(clock, {"uav": uav}).ugv


def test_only_drivers_join_a_team():
    clock, uav, _ = _drivers()
    with pytest.raises(TypeError, match="not a driver"):
        RobotTeam(clock, {"uav": uav, "ugv": object()})  # type: ignore[dict-item]
