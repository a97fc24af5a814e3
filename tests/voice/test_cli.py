"""``multibot plan --audio`` and ``multibot run --audio`` in a subprocess, as a user runs them."""

import json
import subprocess
import sys

import pytest

from multibot.cli import main
from tests.voice.speech import needs_tools, spoken


def _cli(*args, timeout=120):
    return subprocess.run([sys.executable, "-m", "multibot.cli", *args], capture_output=True,
                          text=True, timeout=timeout)


@needs_tools
def test_plan_audio_json_adds_the_transcript(wav_dir):
    wav = spoken(wav_dir, "the drone takes off to five meters")
    out = _cli("plan", "--audio", str(wav), "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["tasks"] == [{"robot": "uav", "task": "takeoff", "params": {"altitude": 5.0}}]
    assert "take off" in data["transcript"] or "takes off" in data["transcript"]
    assert 0.0 < data["confidence"] <= 1.0
    readable = _cli("plan", "--audio", str(wav))
    assert readable.returncode == 0 and readable.stdout.startswith("Heard: ")
    assert "uav.takeoff(altitude=5.0)" in readable.stdout


@needs_tools
def test_run_audio_moves_the_robots(wav_dir):
    wav = spoken(wav_dir, "the car drives to the point two, three")
    out = _cli("run", "--audio", str(wav), "--seed", "1", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["success"] and data["transcript"]
    assert data["plan"]["tasks"][0]["task"] == "goPosition"
    ugv = data["final"]["ugv"]
    assert abs(ugv["x"] - 2) < 0.5 and abs(ugv["y"] - 3) < 0.5


@pytest.mark.parametrize("command", ["plan", "run"])
def test_bad_missing_and_non_wav_files_are_one_line_and_exit_2(command, tmp_path, capsys):
    text = tmp_path / "notes.wav"
    text.write_text("not audio")
    short = tmp_path / "short.wav"
    short.write_bytes(b"RIFF\x04\x00\x00\x00WAVE")
    for path, why in ((tmp_path / "missing.wav", "no such file"), (text, "not a WAV"),
                      (short, "broken WAV")):
        assert main([command, "--audio", str(path), "--json"]) == 2
        out = capsys.readouterr()
        assert out.out == "" and why in out.err
        assert out.err.count("\n") == 1 and "Traceback" not in out.err


def test_audio_and_a_typed_command_together_are_refused(tmp_path, capsys):
    assert main(["plan", "drone take off", "--audio", str(tmp_path / "x.wav")]) == 2
    assert "--audio" in capsys.readouterr().err
