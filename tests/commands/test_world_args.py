"""``--arena``, ``--boxes`` and ``--world`` on the command line (shared/CONTRACT.md, "Sites and
fleets"), end to end through ``multibot``."""

import json

import pytest

from multibot.cli import main
from multibot.robots.perception.detector import MODEL_PATH

needs_model = pytest.mark.skipif(not MODEL_PATH.is_file(), reason="the digit model is not built")


def test_sim_generates_a_larger_arena_at_the_default_density(capsys):
    assert main(["sim", "--seed", "3", "--arena", "40", "--json"]) == 0
    world = json.loads(capsys.readouterr().out)
    assert world["arena"] == {"size": 40.0} and 24 <= len(world["obstacles"]) <= 40
    assert main(["sim", "--seed", "3", "--arena", "40", "--boxes", "0,0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["obstacles"] == []


@pytest.mark.parametrize(("argv", "message"), [
    (["sim", "--arena", "1000"], "--arena: 1000 m is outside 4-200 m"),
    (["run", "--arena", "2", "--plan-json", "[]"], "--arena: 2 m is outside 4-200 m"),
    (["sim", "--arena", "20", "--boxes", "9,3"], "MIN <= MAX"),
    (["bench", "missions", "--arena", "300"], "outside 4-200 m"),
])
def test_bad_sizes_are_one_line_refusals(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err


def test_run_refuses_a_world_file_whose_arena_is_too_large(tmp_path, capsys):
    big = tmp_path / "big.yaml"
    big.write_text("arena: {size: 1000}\n")
    assert main(["run", "--world", str(big), "--plan-json", "[]"]) == 2
    assert "arena.size: 1000 m is outside" in capsys.readouterr().err


def test_run_drives_to_a_point_of_a_world_file_beyond_the_paper_arena(tmp_path, capsys):
    site = tmp_path / "site.yaml"
    site.write_text("arena: {size: 36}\nrobots: {ugv: {x: 12, y: 12}, uav: {x: 12, y: 14}}\n")
    plan = {"tasks": [{"robot": "ugv", "task": "goPosition", "params": {"x": 15.5, "y": 14}}]}
    assert main(["run", "--world", str(site), "--plan-json", json.dumps(plan), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["success"], out["reason"]
    assert abs(out["final"]["ugv"]["x"] - 15.5) < 0.35 and abs(out["final"]["ugv"]["y"] - 14) < 0.35


@needs_model
def test_a_40_m_world_end_to_end_search_then_go_to_the_number(capsys):
    plan = {"tasks": [{"robot": "uav", "task": "searchNum", "params": {"number": 7}},
                      {"robot": "ugv", "task": "goToNum", "params": {"number": 7}}]}
    assert main(["run", "--seed", "4", "--arena", "40", "--plan-json", json.dumps(plan),
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["success"], out["reason"]
    assert out["collisions"] == 0
    assert main(["sim", "--seed", "4", "--arena", "40", "--json"]) == 0
    world = json.loads(capsys.readouterr().out)
    mark = next(m for m in world["landmarks"] if m["number"] == 7)
    ugv = out["final"]["ugv"]
    assert abs(ugv["x"] - mark["x"]) < 1.0 and abs(ugv["y"] - mark["y"]) < 1.0
