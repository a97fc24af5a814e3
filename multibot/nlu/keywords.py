"""A keyword clause classifier: the deterministic baseline the learned one is measured against.

Same interface as ``ClauseClassifier`` (``predict(texts) -> [(label, 1.0)]``), rules written
from the task descriptions of the competency library: the first rule whose words occur in the
clause wins. Used by the ``tuned-keywords`` backend of ``multibot bench nlu`` only, to show
what the learned classifier adds on phrasing that no rule lists (docs/nlu.md).
"""

from __future__ import annotations

import re

_WORD = re.compile(r"[a-z]+|\(3, 4\)|\d+")

RULES: tuple[tuple[str, frozenset[str]], ...] = (
    ("UNKNOWN", frozenset({"pick", "picks", "grab", "grabs", "drop", "drops", "land", "lands",
                           "photo", "picture", "video", "honk", "honks", "open", "opens",
                           "charge", "spray", "flip", "dance", "sing", "rotate", "spin",
                           "follow", "follows", "deliver", "carry", "push", "tow", "patrol",
                           "circle", "orbit", "beep", "flash", "measure", "play", "weather",
                           "joke"})),
    ("TAKEOFF", frozenset({"takeoff", "launch", "airborne", "liftoff"})),
    ("UNDER", frozenset({"under", "underneath", "below", "beneath"})),
    ("SEARCH", frozenset({"search", "searches", "find", "finds", "look", "looks", "locate",
                          "locates", "seek", "scan", "hunt", "spot", "found", "located"})),
    ("POINT", frozenset({"(3, 4)"})),
    ("REF", frozenset({"there", "it", "that"})),
    ("NUMGO", frozenset({"7"})),
)
_GO = frozenset({"go", "goes", "move", "moves", "drive", "drives", "head", "heads", "reach",
                 "reaches", "travel", "travels", "navigate", "send", "fly", "flies"})


class KeywordClassifier:
    """First matching keyword rule; ``take off`` / ``lift off`` as two words count too."""

    labels = ("TAKEOFF", "POINT", "SEARCH", "NUMGO", "UNDER", "REF", "NONE", "UNKNOWN")

    def label(self, text: str) -> str:
        words = _WORD.findall(text.lower())
        found = set(words)
        found |= {"takeoff" for a, b in zip(words, words[1:], strict=False)
                  if a in ("take", "takes", "lift", "lifts", "taking") and b == "off"}
        drone = "drone" in found
        for label, keys in RULES:
            if label == "UNDER" and not drone:
                continue
            if label == "REF" and not found & _GO:
                continue
            if found & keys:
                return label
        if drone and found & _GO:  # "the car goes to the drone"
            return "UNDER"
        return "NONE"

    def predict(self, texts: list[str]) -> list[tuple[str, float]]:
        return [(self.label(t), 1.0) for t in texts]
