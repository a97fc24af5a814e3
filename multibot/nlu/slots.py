"""Slot extraction: points, altitudes and digits in a normalised token list (deterministic).

Each slot found is replaced by one placeholder token (``<p0>``, ``<a0>``, ``<n0>``) and kept
in a table, so that the clause classifier sees the words of the command with canonical values
(``canonical_text``) and the parser reads the values back from the table. Notations read:

- points: ``(3, -4)``, ``[3, -4]``, ``(3 -4)``, ``3, -4``, ``x 3 y -4``, ``x = 3, y = -4``,
  ``x: 3 and y: -4``, ``point 3 and -4``, and a third value as altitude ``(3, -4, 2)``;
- altitudes [m]: ``5 m``, ``5 meters``/``metres``, ``altitude 5``, ``height of 5``, ``z = 5``;
- durations [s]: ``5 s``, ``5 seconds``/``sec``/``secs``, ``2 minutes``/``min``, ``a minute``;
- digits: any other number (its range is checked by the Clue Core's validation).

Each placeholder also keeps its surface form (the numbers as the operator wrote them), so that a
refusal quotes the command's own values, never the canonical ones the classifier sees.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

UNIT_WORDS = frozenset({"m", "meter", "meters", "metre", "metres", "mtr", "mtrs"})
SECOND_WORDS = {"s": 1.0, "sec": 1.0, "secs": 1.0, "second": 1.0, "seconds": 1.0,
                "min": 60.0, "mins": 60.0, "minute": 60.0, "minutes": 60.0}
ALT_WORDS = frozenset({"altitude", "height", "z", "elevation"})
POINT_WORDS = frozenset({"point", "coordinate", "coordinates", "coords", "position", "location",
                         "spot", "place", "to", "at", "pos", "gotopoint", "goposition",
                         "waypoint", "setpoint", "target", "destination", "goal"})
_LINKS = frozenset({"=", ":", "is", "equals", "equal", "of", "at", "as"})
_OPEN = {"(": ")", "[": "]", "{": "}", "<": ">"}
_SEPS = frozenset({",", ";", "/", "|"})
_NUM = re.compile(r"-?\d+(?:\.\d+)?")


def is_num(tok: str) -> bool:
    return bool(_NUM.fullmatch(tok))


def _value(tok: str) -> float | int:
    return float(tok) if "." in tok else int(tok)


@dataclass
class Slots:
    """Placeholder -> value: points (x, y, z or None), altitudes [m], digits."""

    points: dict[str, tuple[float, float, float | None]] = field(default_factory=dict)
    altitudes: dict[str, float] = field(default_factory=dict)
    numbers: dict[str, float | int] = field(default_factory=dict)
    durations: dict[str, float] = field(default_factory=dict)
    surface: dict[str, str] = field(default_factory=dict)  # placeholder -> text as written


CANONICAL = {"p": "(3, 4)", "a": "5 meters", "n": "7", "d": "5 seconds"}


def placeholder_kind(tok: str) -> str | None:
    """``"p"``, ``"a"`` or ``"n"`` for a placeholder token, else None."""
    if len(tok) >= 3 and tok[0] + tok[-1] == "<>" and tok[1] in "pand" and tok[2:-1].isdigit():
        return tok[1]
    return None


def canonical_text(tokens: list[str], surface: dict[str, str] | None = None) -> str:
    """The clause as the classifier sees it: placeholders as canonical values (or, with
    ``surface``, as the operator wrote them)."""
    words = [surface[t] if surface and t in surface else CANONICAL.get(placeholder_kind(t) or "", t)
             for t in tokens]
    text = " ".join(words)
    return re.sub(r" ([,.;:?!)\]])", r"\1", text).replace("( ", "(")


def _skip_links(toks: list[str], i: int) -> int:
    while i < len(toks) and toks[i] in _LINKS:
        i += 1
    return i


def _unit_after(toks: list[str], i: int) -> bool:
    return i < len(toks) and toks[i] in UNIT_WORDS


def _labelled(toks: list[str], i: int) -> tuple[list[str], int] | None:
    """``x [=] NUM [,|and] y [=] NUM [[,|and] z [=] NUM]`` starting at ``i``."""
    vals: list[str] = []
    j = i
    for label in ("x", "y", "z"):
        if label != "x":
            k = j
            while k < len(toks) and toks[k] in (",", "and", ";"):
                k += 1
            if k >= len(toks) or toks[k] != label:
                break
            j = k
        if j >= len(toks) or toks[j] != label:
            return None
        k = _skip_links(toks, j + 1)
        if k >= len(toks) or not is_num(toks[k]):
            return None
        vals.append(toks[k])
        j = k + 1
        if _unit_after(toks, j):
            j += 1
    return (vals, j) if len(vals) >= 2 else None


def _bracketed(toks: list[str], i: int) -> tuple[list[str], int] | None:
    close = _OPEN.get(toks[i])
    if close is None:
        return None
    vals: list[str] = []
    j = i + 1
    while j < len(toks) and len(vals) < 3:
        if not is_num(toks[j]):
            return None
        vals.append(toks[j])
        j += 1
        if _unit_after(toks, j):
            j += 1
        if j < len(toks) and toks[j] == close:
            return (vals, j + 1) if len(vals) >= 2 else None
        if j < len(toks) and (toks[j] in _SEPS or toks[j] == "and"):
            j += 1
    return None


NUMBER_WORDS = frozenset({"number", "numbers", "digit", "digits", "landmark", "landmarks",
                          "markers", "marker"})


def _bare(toks: list[str], i: int) -> tuple[list[str], int] | None:
    """``NUM , NUM [, NUM]``; with ``and`` or a space only right after a point word."""
    if not is_num(toks[i]) or _unit_after(toks, i + 1):
        return None
    if i > 0 and toks[i - 1] in NUMBER_WORDS:  # "numbers 1, 2 and 3": digits, not a point
        return None
    after_point_word = i > 0 and (toks[i - 1] in POINT_WORDS or
                                  (i > 1 and toks[i - 2] in POINT_WORDS and toks[i - 1] == "the"))
    vals = [toks[i]]
    j = i + 1
    while len(vals) < 3 and j < len(toks):
        sep = toks[j]
        if sep in _SEPS or (sep == "and" and after_point_word and len(vals) == 1):
            k = j + 1
        elif is_num(sep) and after_point_word and len(vals) == 1:
            k = j
        else:
            break
        if k >= len(toks) or not is_num(toks[k]):
            break
        if len(vals) == 2 and _unit_after(toks, k + 1):
            break  # "(3, 4), 5 m": the third value is an altitude, read below
        vals.append(toks[k])
        j = k + 1
    return (vals, j) if len(vals) >= 2 else None


def extract(tokens: list[str]) -> tuple[list[str], Slots]:
    """Replace the slots of ``tokens`` by placeholders; returns (masked tokens, slot table)."""
    slots = Slots()
    out: list[str] = []
    i = 0
    while i < len(tokens):
        tok = tokens[i]
        found = (_labelled(tokens, i) if tok == "x" else None) or _bracketed(tokens, i) or (
            _bare(tokens, i) if is_num(tok) else None)
        if found:
            vals, i = found
            key = f"<p{len(slots.points)}>"
            z = float(vals[2]) if len(vals) > 2 else None
            slots.points[key] = (float(vals[0]), float(vals[1]), z)
            slots.surface[key] = "(" + ", ".join(vals) + ")"
            out.append(key)
            continue
        half = tok == "half" and tokens[i + 1:i + 2] in (["a"], ["an"])
        j = i + 2 if half else i + 1
        if (half or tok in ("a", "an")) and j < len(tokens) and tokens[j] in SECOND_WORDS \
                and len(tokens[j]) > 3:  # "a minute", "half a minute"
            key = f"<d{len(slots.durations)}>"
            slots.durations[key] = SECOND_WORDS[tokens[j]] * (0.5 if half else 1)
            slots.surface[key] = " ".join(tokens[i:j + 1])
            out.append(key)
            i = j + 1
            continue
        if tok in ALT_WORDS:
            k = _skip_links(tokens, i + 1)
            if k < len(tokens) and is_num(tokens[k]):
                key = f"<a{len(slots.altitudes)}>"
                slots.altitudes[key] = float(tokens[k])
                slots.surface[key] = tokens[k]
                out.extend([tok, key])
                i = k + 1 + (1 if _unit_after(tokens, k + 1) else 0)
                continue
        if is_num(tok):
            if _unit_after(tokens, i + 1):
                key = f"<a{len(slots.altitudes)}>"
                slots.altitudes[key] = float(tok)
                slots.surface[key] = f"{tok} {tokens[i + 1]}"
                out.append(key)
                i += 2
                continue
            if i + 1 < len(tokens) and tokens[i + 1] in SECOND_WORDS:
                key = f"<d{len(slots.durations)}>"
                slots.durations[key] = float(tok) * SECOND_WORDS[tokens[i + 1]]
                slots.surface[key] = f"{tok} {tokens[i + 1]}"
                out.append(key)
                i += 2
                continue
            key = f"<n{len(slots.numbers)}>"
            slots.numbers[key] = _value(tok)
            slots.surface[key] = tok
            out.append(key)
            i += 1
            continue
        out.append(tok)
        i += 1
    return out, slots
