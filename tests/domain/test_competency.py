import copy

import pytest
import yaml

from multibot.domain.competency import DEFAULT_PATH, load_library, parse_library
from multibot.domain.errors import ConfigError


@pytest.fixture()
def raw():
    return yaml.safe_load(DEFAULT_PATH.read_text())


def test_packaged_library_has_the_six_contract_tasks(library):
    assert set(library.robots["uav"].tasks) >= {"takeoff", "goToPoint", "searchNum"}
    assert set(library.robots["ugv"].tasks) >= {"goPosition", "goToUavLoc", "goToNum"}
    assert library.robots["ugv"].kind == "ground"


def test_unknown_key_names_the_field_and_suggests(raw):
    bad = copy.deepcopy(raw)
    bad["robots"]["uav"]["tasks"]["takeoff"]["parmas"] = bad["robots"]["uav"]["tasks"][
        "takeoff"].pop("params")
    with pytest.raises(ConfigError, match=r"robots\.uav\.tasks\.takeoff\.parmas.*'params'"):
        parse_library(bad)


def test_wrong_type_names_the_field(raw):
    raw["robots"]["ugv"]["tasks"]["goToNum"]["params"]["number"]["type"] = "string"
    with pytest.raises(ConfigError, match=r"robots\.ugv\.tasks\.goToNum\.params\.number\.type"):
        parse_library(raw)


def test_example_with_unknown_task_is_rejected(raw):
    raw["robots"]["uav"]["tasks"]["takeoff"]["examples"][0]["tasks"][0]["task"] = "fly"
    with pytest.raises(ConfigError, match="unknown task 'fly'"):
        parse_library(raw)


def test_unreadable_file_is_a_config_error(tmp_path):
    path = tmp_path / "lib.yaml"
    path.write_text("robots: [unclosed")
    with pytest.raises(ConfigError, match="cannot read"):
        load_library(path)


def test_arena_bounds(library):
    assert library.arena.contains(0, 0)
    assert library.arena.contains(library.arena.half_extent, -library.arena.half_extent)
    assert not library.arena.contains(library.arena.size / 2 + 0.1, 0)
