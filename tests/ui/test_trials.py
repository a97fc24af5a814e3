"""Trial timer and Table 2 questionnaire, written as JSON Lines."""

import json

import pytest

from multibot.domain.errors import RefusalError
from multibot.ui.trials import TrialRecorder, check_score


def test_a_trial_is_timed_scored_and_written(tmp_path):
    rec = TrialRecorder(tmp_path / "out" / "trials.jsonl", seed=7)
    rec.start("mix", target=4, participant="P01", sim_time=10.0)
    trial = rec.finish(True, reason="UGV reached number 4", sim_time=40.5)
    assert trial.completion_s is not None and trial.completion_s >= 0
    assert trial.sim_s == 30.5
    rec.answer(8, 3)
    lines = (tmp_path / "out" / "trials.jsonl").read_text().splitlines()
    record = json.loads(lines[0])
    assert record["condition"] == "mix" and record["target"] == 4 and record["seed"] == 7
    assert record["self_evaluation"] == 8 and record["consumption"] == 3
    assert record["success"] is True and record["participant"] == "P01"
    assert not any(k.startswith("_") for k in record)
    assert rec.current is None and rec.records() == [record]


@pytest.mark.parametrize("value", [-1, 11, 2.5, "7", True, None])
def test_scores_outside_0_to_10_are_refused(value):
    with pytest.raises(RefusalError):
        check_score("consumption", value)


def test_order_is_enforced(tmp_path):
    rec = TrialRecorder(tmp_path / "t.jsonl")
    with pytest.raises(RefusalError, match="no trial is running"):
        rec.finish(True)
    with pytest.raises(RefusalError, match="unknown condition"):
        rec.start("autopilot")
    rec.start("participant")
    with pytest.raises(RefusalError, match="still running"):
        rec.start("participant")
    with pytest.raises(RefusalError, match="no finished trial"):
        rec.answer(5, 5)


def test_an_unanswered_trial_keeps_its_time(tmp_path):
    rec = TrialRecorder(tmp_path / "t.jsonl")
    rec.start("participant")
    rec.finish(False, reason="given up")
    rec.start("mix")  # the first one is written without scores
    rec.finish(True)
    rec.close()
    records = rec.records()
    assert [r["trial"] for r in records] == [1, 2]
    assert records[0]["self_evaluation"] is None and records[0]["reason"] == "given up"
