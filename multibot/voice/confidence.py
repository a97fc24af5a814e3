"""How likely a transcript is to be what was said: the decoder's posteriors, calibrated.

The lowest word posterior of the lattice (the confidence before this module) is a number
without a meaning (its median for right plans was 0.29) and a poor guide: any word heard with
little certainty ("the", "please") makes a right command look unsure. Measured on generated
dev commands, the words that decide whether a plan that runs is the right one are the number
words (digits, coordinates, altitudes, durations): a misheard robot or action mostly makes a
plan that the planner refuses (nothing moves), a misheard number a plan that runs. Telling a
right plan from a wrong one that would run (area under the ROC curve, dev seed 101 / the
same commands decoded with the older language model): the lowest posterior of any word
0.56 / 0.57, of the words but fillers 0.60 / 0.64, of the number words **0.69 / 0.74**;
adding the mean posterior, the utterance score per frame, or whether the plain and the
frequency-warped decoder (or their plans) agree did not add to it.

The confidence is a logistic model of that one feature, fitted on generated dev commands
(``multibot bench voice --dev 40 --dev-seed 101 --fit-confidence``; never on a frozen test
set) over the utterances whose plan is right or would move a robot; it is the probability
that the transcript's plan is the spoken one's. A transcript without a number word gets the
model's value at posterior 1.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

NUMBER_WORDS = frozenset(
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
    "fifteen sixteen seventeen eighteen nineteen twenty thirty forty fifty sixty seventy "
    "eighty ninety hundred minus negative point".split())
FLOOR = 1e-4  # posteriors are clipped here before the log
# fitted: multibot bench voice --dev 40 --dev-seed 101 --fit-confidence (see docs/voice.md)
WEIGHTS = (1.737, 0.664)  # bias, log of the lowest number-word posterior


def features(words: Sequence[tuple[str, float]]) -> list[float]:
    """The model's inputs for a transcript's (word, posterior) pairs."""
    numbers = [min(1.0, max(FLOOR, p)) for w, p in words if w in NUMBER_WORDS] or [1.0]
    return [1.0, math.log(min(numbers))]


def calibrated(words: Sequence[tuple[str, float]], weights: Sequence[float] = WEIGHTS) -> float:
    """The probability, in [0, 1], that the transcript is right (0 for nothing heard)."""
    if not words:
        return 0.0
    z = sum(w * x for w, x in zip(weights, features(words), strict=True))
    return 1.0 / (1.0 + math.exp(-max(-50.0, min(50.0, z))))


def fit(rows: Sequence[Sequence[float]], right: Sequence[bool], l2: float = 1e-2,
        steps: int = 50) -> tuple[float, ...]:
    """Logistic-regression weights (Newton's method, a little L2) for feature ``rows``."""
    x, y = np.asarray(rows, dtype=float), np.asarray(right, dtype=float)
    w = np.zeros(x.shape[1])
    for _ in range(steps):
        p = 1.0 / (1.0 + np.exp(-np.clip(x @ w, -50, 50)))
        grad = x.T @ (p - y) + l2 * w
        hess = (x * (p * (1 - p))[:, None]).T @ x + l2 * np.eye(len(w))
        w -= np.linalg.solve(hess, grad)
    return tuple(round(float(v), 3) for v in w)
