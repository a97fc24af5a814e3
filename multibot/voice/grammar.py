"""A JSGF grammar of spoken commands, generated from the competency library.

The same sources as the trigram of ``multibot/voice/language.py``, as a grammar instead of
counts: the robots' aliases from the library, the phrase templates of the NLU generator
(``multibot/nlu/datagen.py``: the six tasks, land / return / hold, references, pieces without an
action, capabilities the robots lack), numbers as spoken (``minus three point five``),
points, altitudes, digits and durations, the sequence words and the override words. A
sentence outside it cannot be heard: pocketsphinx's finite-state search only follows the
grammar.
"""

from __future__ import annotations

import re

from multibot.domain.competency import CompetencyLibrary
from multibot.nlu import datagen as dg
from multibot.voice.language import ONES, TENS, spoken_words
from multibot.voice.overrides import override_phrases

PRE = ["please", "could you", "can you", "i'd like you to", "kindly", "ok", "okay", "hey",
       "now", "i want to", "first"]
POST = ["please", "now", "thanks", "thank you", "over"]
JOIN = ["then", "and then", "after that", "and after that", "and", "afterwards", "next",
        "and finally", "finally", "lastly", "then finally"]
DETERMINERS = ["the", "our", "your"]
SLOT = re.compile(r"\{(\w+)\}")
KINDS = {  # clause rule -> (templates, robot, go words)
    "takeoff": (dg.TAKEOFF + dg.TAKEOFF_ALT, "uav", None),
    "fly": (dg.POINT, "uav", "air"),
    "drive": (dg.POINT, "ugv", "ground"),
    "search": (dg.SEARCH, "uav", None),
    "numgo": (dg.NUMGO, "ugv", "ground"),
    "under": (dg.UNDER, "ugv", "ground"),
    "ref": (dg.REF, "ugv", "ground"),
    "land": (dg.LAND + dg.LAND_AT, "uav", None),
    "home_uav": (dg.HOME, "uav", "air"),
    "home_ugv": (dg.HOME, "ugv", "ground"),
    "hold_uav": (dg.HOLD + dg.HOLD_BARE, "uav", None),
    "hold_ugv": (dg.HOLD + dg.HOLD_BARE, "ugv", None),
    "none": (dg.NONE, "any", None),
    "unknown": (dg.UNKNOWN, "any", None),
}


def _alt(items: list[str]) -> str:
    return "(" + " | ".join(dict.fromkeys(items)) + ")"


def _words(text: str, known: frozenset[str]) -> str | None:
    words = spoken_words(text)
    return " ".join(words) if all(w in known for w in words) else None


def _expansion(template: str, robot: str, go: str | None, known: frozenset[str]) -> str | None:
    """A template as a JSGF expansion (slots as rule references), None when one of its
    words cannot be pronounced."""
    template = template.replace("'s ", " ").replace("-", " ")
    parts, pos = [], 0
    for m in SLOT.finditer(template):
        literal = _words(template[pos:m.start()], known)
        if literal is None:
            return None
        parts.append(literal)
        slot = m.group(1)
        ref = {"r": f"<{robot}>", "u": "<uav>", "v": "<ugv>", "p": "<point>", "n": "<dphrase>",
               "a": "<altitude>", "d": "<duration>", "go": f"<go_{go or 'any'}3>",
               "go0": f"<go_{go or 'any'}0>"}[slot]
        parts.append(ref)
        pos = m.end()
    literal = _words(template[pos:], known)
    if literal is None:
        return None
    parts.append(literal)
    text = " ".join(p for p in parts if p)
    return text or None


def _known(phrases: list[str], known: frozenset[str]) -> list[str]:
    return [p for p in phrases if all(w in known for w in p.split())]


def _robot_rule(library: CompetencyLibrary, name: str, known: frozenset[str]) -> str:
    aliases = [spoken for a in library.robots[name].aliases + [name]
               if (spoken := _words(a, known))]
    return f"[{_alt(DETERMINERS)}] {_alt(aliases)} | it"


def jsgf_text(library: CompetencyLibrary, known: frozenset[str]) -> str:
    """The grammar, every word of which is in ``known`` (the dictionary's words)."""
    ones, teens = ONES[1:10], ONES[10:20]
    rules = {
        "uav": _robot_rule(library, "uav", known),
        "ugv": _robot_rule(library, "ugv", known),
        "whole": " | ".join(["zero", *ones, *teens] +
                            [f"{t} [{_alt(ones)}]" for t in TENS[2:]] + ["a hundred"]),
        "num": "[minus | negative] <whole> [point " + _alt(ONES) + "]",
        "point": f"[[the] {_alt(['point', 'coordinates', 'coordinate', 'position', 'location', 'spot'])}] "
                 "(<num> <num> [<num>] | x [equals] <num> [and] y [equals] <num> "
                 "[z [equals] <num>])",
        "altitude": "<num> [meters | metres | meter]",
        "dphrase": "[[the] (number | digit | landmark | marker | sticker with | landmark number | "
                   "landmark with the number)] <num> [landmark | sign | on the ground]",
        "duration": "<num> " + _alt(_known(["seconds", "second", "s", "sec", "secs", "minutes",
                                             "minute", "min"], known)) + " | "
                    + " | ".join(_known(["a minute", "an hour"], known)),
    }
    go = {"any": dg.GO_ANY, "air": dg.GO_ANY + dg.GO_AIR, "ground": dg.GO_ANY + dg.GO_GROUND}
    for kind, pairs in go.items():
        rules[f"go_{kind}3"] = _alt([" ".join(spoken_words(p[0])) for p in pairs])
        rules[f"go_{kind}0"] = _alt([" ".join(spoken_words(p[1])) for p in pairs])
    rules["any"] = "<uav> | <ugv>"
    for kind, (templates, robot, go_kind) in KINDS.items():
        alts = [e for t in templates if (e := _expansion(t, robot, go_kind, known))]
        rules[kind] = _alt(alts)
    clause = _alt([f"<{k}>" for k in KINDS])
    rules["step"] = f"[<any>] {clause} [<any>]"
    rules["override"] = _alt([" ".join(spoken_words(p)) for p in override_phrases()])
    lines = ["#JSGF V1.0;", "grammar commands;",
             f"public <command> = <override> | [{_alt(_known(PRE, known))}] <step> "
             f"({_alt(_known(JOIN, known))} <step>)* [{_alt(_known(POST, known))}];"]
    lines += [f"<{name}> = {body};" for name, body in rules.items()]
    return "\n".join(lines) + "\n"


def grammar_words(text: str) -> frozenset[str]:
    """The words of a JSGF text (for the dictionary)."""
    body = re.sub(r"<[^>]*>|#JSGF V1\.0;|grammar commands;|public", " ", text)
    return frozenset(re.findall(r"[a-z][a-z']*", body))
