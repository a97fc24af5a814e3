import io
import json
import subprocess
import sys

import pytest

from multibot.cli import main
from multibot.commands.plan import format_plan
from multibot.domain.tasks import Plan, Task

SEARCH3 = '{"tasks": [{"robot": "uav", "task": "searchNum", "params": {"number": 3}}]}'


@pytest.fixture()
def scripted_config(tmp_path):
    """A configuration whose scripted backend answers SEARCH3 to anything."""
    f = tmp_path / "c.yaml"
    replies = json.dumps([SEARCH3] * 9)
    f.write_text(f"backend: scripted\nbackends: {{scripted: {{replies: {replies}}}}}\n")
    return str(f)


def test_plan_json(capsys, scripted_config):
    assert main(["plan", "--json", "--config", scripted_config, "Drone find 3"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads(SEARCH3)


def test_plan_for_a_person(capsys, scripted_config):
    assert main(["plan", "--config", scripted_config, "Drone", "find", "3"]) == 0
    out = capsys.readouterr().out
    assert "Plan for: Drone find 3" in out and "1. uav.searchNum(number=3)" in out


def test_refusal_for_a_person_and_as_json(capsys, tmp_path):
    assert main(["plan", "--backend", "nope", "UAV take off"]) == 1
    assert "reason: language backend failed: unknown language backend 'nope'" in (
        capsys.readouterr().out)
    assert main(["plan", "--json", "--backend", "nope", "UAV take off"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["tasks"] == [] and "unknown language backend" in obj["error"]


def test_jsonl_one_line_per_input_line_whatever_happens(monkeypatch, capsys, scripted_config):
    monkeypatch.setattr(sys, "stdin", io.StringIO("find 3\n\nfind 3\n" + "x" * 3000 + "\n"))
    assert main(["plan", "--jsonl", "--config", scripted_config]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 4
    objs = [json.loads(line) for line in lines]
    assert objs[0] == objs[2] == json.loads(SEARCH3)
    assert objs[1] == {"tasks": [], "error": "empty command"}
    assert "longer than" in objs[3]["error"]


def test_jsonl_when_the_backend_cannot_start(monkeypatch, capsys):
    monkeypatch.setattr(sys, "stdin", io.StringIO("a\nb\nc\n"))
    assert main(["plan", "--jsonl", "--backend", "nope"]) == 0
    objs = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert len(objs) == 3 and all(o["tasks"] == [] and "nope" in o["error"] for o in objs)


def test_usage_errors(capsys):
    assert main(["plan"]) == 2
    assert main(["plan", "--jsonl", "x"]) == 2


def test_prompt_prints_the_rule_text(capsys, library):
    from multibot.core.rules import rule_text

    assert main(["prompt"]) == 0
    assert capsys.readouterr().out.strip() == rule_text(library)
    assert main(["prompt", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)[0]["role"] == "system"
    assert main(["prompt", "--few-shot"]) == 0
    assert "[assistant] {" in capsys.readouterr().out


def test_format_plan():
    assert format_plan("c", Plan(error="why")) == "Refused: c\n  reason: why"
    assert "2. ugv.goToUavLoc()" in format_plan("c", Plan((Task("uav", "takeoff"),
                                                           Task("ugv", "goToUavLoc"))))


def test_jsonl_real_stdin_in_a_subprocess(tmp_path, scripted_config):
    """The installed entry point, real pipes and an undecodable byte."""
    proc = subprocess.run(
        [sys.executable, "-m", "multibot.cli", "plan", "--jsonl", "--config", scripted_config],
        input=b"find 3\n\xff\xfe\nfind 3", capture_output=True, timeout=60, check=True)
    lines = proc.stdout.decode().splitlines()
    assert len(lines) == 3 and all("tasks" in json.loads(line) for line in lines)
