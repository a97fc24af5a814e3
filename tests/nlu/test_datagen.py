"""The seeded generator: determinism, valid task codes, classifier training."""

from __future__ import annotations

import numpy as np

from multibot.core.validate import validate_tasks
from multibot.domain.tasks import Task
from multibot.nlu.compose import dev_records, training_clauses, typo
from multibot.nlu.datagen import imperative
from multibot.nlu.intent import LABELS, ClauseClassifier
from multibot.nlu.train import train


def test_seeded_and_valid(library) -> None:
    a = dev_records(library, seed=3, per_task=4, multi=4, refuse=4)
    b = dev_records(library, seed=3, per_task=4, multi=4, refuse=4)
    assert a == b
    assert a != dev_records(library, seed=4, per_task=4, multi=4, refuse=4)
    for rec in a:
        if rec["tasks"]:
            validate_tasks([Task.from_dict(t) for t in rec["tasks"]], library)


def test_training_clauses_cover_every_label(library) -> None:
    labels = {lab for _, lab in training_clauses(library, seed=0, per_label=10)}
    assert labels == set(LABELS)


def test_helpers() -> None:
    assert imperative("picks up the box") == "pick up the box"
    assert imperative("does a flip") == "do a flip"
    assert imperative("flashes its lights") == "flash its lights"
    rng = np.random.default_rng(0)
    assert typo(rng, "go to the number", 0.0) == "go to the number"


def test_small_training_run_gives_a_working_classifier(library, tmp_path) -> None:
    path = tmp_path / "clf.npz"
    summary = train(path, seed=0, per_label=12, library=library)
    assert summary["examples"] > 50 and summary["train_accuracy"] > 0.8
    clf = ClauseClassifier.load(path)
    assert clf.weights.shape[1] == len(LABELS)
    (label, prob), = clf.predict(["the drone takes off"])
    assert label in LABELS and 0 < prob <= 1
