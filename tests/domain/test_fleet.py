"""Fleet names: one robot of a type keeps the type's name, several are numbered."""

import pytest

from multibot.domain.errors import ConfigError
from multibot.domain.fleet import fleet_names, parse_fleet, robot_number, robot_type


def test_one_robot_of_a_type_keeps_its_name_several_are_numbered():
    assert fleet_names({"uav": 1, "ugv": 1}) == ("uav", "ugv")
    assert fleet_names(parse_fleet("uav=2,ugv=3")) == ("uav1", "uav2", "ugv1", "ugv2", "ugv3")
    assert fleet_names(parse_fleet("ugv=2")) == ("uav", "ugv1", "ugv2")


def test_a_name_tells_its_type_and_number():
    assert (robot_type("uav2"), robot_number("uav2")) == ("uav", 2)
    assert (robot_type("ugv"), robot_number("ugv")) == ("ugv", None)


@pytest.mark.parametrize("text", ["uav", "uav=0", "uav=5", "car=2", "uav=2,uav=3", "uav=x", ""])
def test_a_bad_fleet_is_a_one_line_refusal(text):
    with pytest.raises(ConfigError) as exc:
        parse_fleet(text)
    assert "--fleet" in str(exc.value) and "\n" not in str(exc.value)
