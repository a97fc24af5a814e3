"""``multibot sim`` and ``multibot bench sim`` through the command line (shared/CONTRACT.md)."""

import json

import cv2

from multibot.cli import main

from .conftest import WORLDS


def test_sim_json_prints_the_world_of_the_seed(capsys):
    assert main(["sim", "--seed", "7", "--json"]) == 0
    first = capsys.readouterr().out
    assert main(["sim", "--seed", "7", "--json"]) == 0
    assert capsys.readouterr().out == first  # byte-identical
    world = json.loads(first)
    assert world["arena"] == {"size": 20.0}
    assert len(world["landmarks"]) == 9 and set(world["robots"]) == {"uav", "ugv"}


def test_sim_render_writes_a_png(tmp_path, capsys):
    out = tmp_path / "world.png"
    assert main(["sim", "--seed", "2", "--render", str(out)]) == 0
    img = cv2.imread(str(out))
    assert img is not None and img.shape[0] == img.shape[1] > 400
    assert "sticker 6" in capsys.readouterr().out


def test_sim_loads_yaml_and_runs(capsys):
    assert main(["sim", "--world", str(WORLDS / "corridor.yaml"), "--run", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["arena"]["size"] == 12.0
    assert out["final"]["uav"]["z"] > 0.5  # took off


def test_sim_refuses_a_bad_world_file(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("arena: {sise: 10}\n")
    assert main(["sim", "--world", str(bad)]) == 2
    assert "did you mean 'size'" in capsys.readouterr().err


def test_bench_sim_json_reports_the_real_time_factor(capsys):
    assert main(["bench", "sim", "--json", "--seconds", "2"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["real_time_factor"] > 0
    assert result["all_sensors"]["produced"]["camera"] >= 59  # 30 Hz for 2 s
    assert result["no_cameras"]["produced"]["camera"] == 0
    down = result["render_stages_cpu_ms"]["downward"]
    assert {"tile_warp", "tile_pyrup", "stickers", "boxes", "blur_noise", "colour"} <= down.keys()
    parts = sum(v for k, v in down.items() if k not in ("total", "colour"))
    assert 0 < parts <= down["total"] * 1.05  # the stages add up to (about) the whole frame


def test_sim_camera_view_from_a_pose(tmp_path, capsys):
    out = tmp_path / "view.png"
    assert main(["sim", "--seed", "1", "--camera", str(out), "--pose", "0,0,6,0.5"]) == 0
    img = cv2.imread(str(out))
    assert img.shape == (480, 640, 3)
    assert main(["sim", "--camera", str(out), "--pose", "1,2"]) == 2
    assert "--pose takes" in capsys.readouterr().err
