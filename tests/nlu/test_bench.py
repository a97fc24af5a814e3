"""``multibot bench nlu``: scoring, the data sets, the command line."""

from __future__ import annotations

import json

import pytest

from multibot.bench.nlu import load_set, score, tasks_match
from multibot.cli import main
from multibot.core.validate import validate_tasks
from multibot.domain.tasks import Task

T = {"robot": "uav", "task": "goToPoint", "params": {"x": 1, "y": 2}}
S = {"robot": "uav", "task": "searchNum", "params": {"number": 3}}


def test_match_rules() -> None:
    assert tasks_match([T, S], [T, S])
    assert not tasks_match([T, S], [S, T])  # order matters
    assert tasks_match([T], [{**T, "params": {"x": 1.0000001, "y": 2.0}}])
    assert not tasks_match([T], [{**T, "params": {"x": 1.001, "y": 2}}])
    assert not tasks_match([T], [{**T, "params": {"x": 1, "y": 2, "z": 3}}])
    assert not tasks_match([T], [{**T, "robot": "ugv"}])
    assert tasks_match([], [])
    assert not tasks_match([], [T])


def test_score_counts_categories_and_refusals() -> None:
    recs = [{"command": "a", "tasks": [T], "category": "goToPoint"},
            {"command": "b", "tasks": [], "category": "refuse"},
            {"command": "c", "tasks": [], "category": "refuse"}]
    plans = [{"tasks": [T]}, {"tasks": [], "error": "no"}, {"tasks": [S]}]
    s = score(recs, plans, [10.0, 20.0, 30.0])
    assert s["correct"] == 2 and s["refused"] == 1 and s["must_refuse"] == 2
    assert s["per_category"]["refuse"]["accuracy"] == 0.5
    assert s["latency_ms"]["median"] == 20.0
    assert s["failures"][0]["command"] == "c"


@pytest.mark.parametrize("name", ["dev", "heldout"])
def test_sets_are_well_formed(name: str, library) -> None:
    records = load_set(name)
    cats = {}
    for rec in records:
        assert set(rec) == {"command", "tasks", "category"}
        cats[rec["category"]] = cats.get(rec["category"], 0) + 1
        if rec["tasks"]:  # every expected plan is itself valid
            validate_tasks([Task.from_dict(t) for t in rec["tasks"]], library)
            single = rec["tasks"][0]["task"]
            assert rec["category"] == ("multi" if len(rec["tasks"]) > 1 else single)
        else:
            assert rec["category"] == "refuse"
    assert cats.get("multi", 0) >= 35 and cats.get("refuse", 0) >= 20
    for task in ("takeoff", "goToPoint", "searchNum", "goPosition", "goToUavLoc", "goToNum"):
        assert cats.get(task, 0) >= (50 if name == "dev" else 15), task


def test_cli_writes_figures(tmp_path, capsys) -> None:
    out = tmp_path / "nlu.json"
    assert main(["bench", "nlu", "--backend", "tuned", "--limit", "6", "--json", str(out),
                 "--plot", str(tmp_path / "nlu.png"), "--quiet", "--set", "dev",
                 "--set", "heldout"]) == 0
    data = json.loads(out.read_text())
    res = data["backends"]["tuned"]["sets"]
    assert set(res) == {"dev", "heldout"} and res["dev"]["n"] == 6 and res["heldout"]["n"] == 6
    printed = capsys.readouterr().out
    assert "tuned" in printed and "remaining failure classes" in printed
    assert (tmp_path / "nlu.png").stat().st_size > 1000


def test_subset_spreads_over_the_set() -> None:
    from multibot.bench.nlu import parse_spec, subset

    records = [{"i": i} for i in range(100)]
    picked = subset(records, 10)
    assert [r["i"] for r in picked] == list(range(0, 100, 10))
    assert subset(records, None) == records and subset(records, 500) == records
    assert parse_spec("openai:base_url=http://127.0.0.1:8/v1,timeout=60") == (
        "openai", {"base_url": "http://127.0.0.1:8/v1", "timeout": 60})
