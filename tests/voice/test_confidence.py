"""The calibrated confidence: features of a transcript, the logistic model and its fit."""

import math

import numpy as np
import pytest

from multibot.voice.confidence import NUMBER_WORDS, WEIGHTS, calibrated, features, fit


def test_the_number_words_set_the_feature():
    words = [("the", 0.05), ("drone", 0.3), ("goes", 0.9), ("to", 0.8), ("minus", 0.6),
             ("three", 0.95), ("two", 0.7)]
    bias, lowest = features(words)
    assert bias == 1.0 and lowest == pytest.approx(math.log(0.6))  # not "the" nor "drone"
    assert features([("drone", 0.2), ("take", 0.9), ("off", 0.9)])[1] == 0.0  # no number
    assert {"minus", "point", "seven"} <= NUMBER_WORDS and "drone" not in NUMBER_WORDS


def test_nothing_heard_has_no_confidence():
    assert calibrated([]) == 0.0


def test_a_surely_heard_number_makes_a_surer_transcript():
    sure = [("search", 0.9), ("for", 0.9), ("seven", 0.98)]
    unsure = [("search", 0.9), ("for", 0.9), ("seven", 0.05)]
    assert 0.0 < calibrated(unsure) < calibrated(sure) < 1.0
    assert WEIGHTS[1] > 0  # fitted: a higher posterior, a higher confidence


def test_fit_separates_right_from_wrong():
    rng = np.random.default_rng(0)
    right = rng.random(300) < 0.5
    rows = [[1.0, float(r) + rng.normal(0, 0.3)] for r in right]
    w = fit(rows, right)
    assert w[1] > 1.0
    p = [calibrated([("one", math.exp(x[1]) if x[1] < 0 else 1.0)], w) for x in rows[:5]]
    assert all(0.0 < v < 1.0 for v in p)
    assert calibrated([("x", 1.0)], (0.0, 1.0)) == pytest.approx(0.5)
