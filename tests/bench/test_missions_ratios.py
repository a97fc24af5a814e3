"""``time_ratios``: the fleet benches' parallel-vs-sequence figures, shared by both backends."""

from multibot.bench.missions import RATIOS, time_ratios


def test_ratio_of_each_pair_that_ran_and_none_for_a_missing_one():
    label, fast, slow = RATIOS[0]
    scenarios = {fast: {"sim_seconds_mean": 6.0}, slow: {"sim_seconds_mean": 8.0}}
    assert time_ratios(scenarios) == {label: 0.75}
    assert time_ratios({fast: {"sim_seconds_mean": 6.0}}) == {}
    assert time_ratios({fast: {"sim_seconds_mean": 6.0}, slow: {"sim_seconds_mean": None}}) == {}
