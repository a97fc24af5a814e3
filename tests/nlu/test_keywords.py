"""The keyword baseline classifier (the ablation of the learned one)."""

from __future__ import annotations

import pytest

from multibot.nlu.keywords import KeywordClassifier


@pytest.mark.parametrize(("text", "label"), [
    ("the drone takes off", "TAKEOFF"),
    ("launch the drone", "TAKEOFF"),
    ("fly to (3, 4)", "POINT"),
    ("the drone looks for the number 7", "SEARCH"),
    ("the car goes to the number 7", "NUMGO"),
    ("the car drives under the drone", "UNDER"),
    ("the car goes to the drone", "UNDER"),
    ("the car goes there", "REF"),
    ("the drone picks up the box", "UNKNOWN"),
    ("hello", "NONE"),
])
def test_rules(text: str, label: str) -> None:
    assert KeywordClassifier().predict([text]) == [(label, 1.0)]
