"""Whole commands from generated clauses: single tasks, sequences, refusals (seeded).

Sequences join 2-3 clauses with sequence words (``then``, ``after that``, ``first ...
finally``), subordinate clauses in both orders (``once it has found 5, ...``, ``... after the
drone has found it``) and pronoun or implicit subjects. Refusals break one value (a digit 0 or
12, a point outside the arena, an altitude above the ceiling), ask for a capability the robots
lack, or ask a ground robot to fly.
"""

from __future__ import annotations

import numpy as np

from multibot.domain.competency import CompetencyLibrary
from multibot.nlu.datagen import SEARCH_IT, Clause, Generator

SIX = ("takeoff", "goToPoint", "searchNum", "goPosition", "goToUavLoc", "goToNum")
LABEL_KINDS = {"TAKEOFF": ["takeoff"], "POINT": ["goToPoint", "goPosition"],
               "SEARCH": ["searchNum"], "NUMGO": ["goToNum"], "UNDER": ["goToUavLoc"],
               "REF": ["ref"], "NONE": ["none"], "UNKNOWN": ["unknown"], "LAND": ["land"],
               "HOME": ["home"], "HOLD": ["hold"]}
EXTRA = ("land", "home", "hold")  # the tasks beyond the paper's six
WRAP_PRE = ["", "", "", "", "please ", "could you ", "can you ", "I'd like you to ",
            "kindly ", "ok, ", "hey, ", "now ", "I want to "]
WRAP_POST = ["", "", "", ".", ".", "!", " please", "?", "。", " now", ", thanks", "！"]
JOIN = [" then ", ", then ", " and then ", ". Then ", "; ", ", after that ", " and after that ",
        ". After that, ", " and ", ", and then ", "，然后 ", ", afterwards ", "，then ",
        ". Next, ", " and finally "]
ROBOT_OF = {"takeoff": "uav", "goToPoint": "uav", "searchNum": "uav", "goPosition": "ugv",
            "goToUavLoc": "ugv", "goToNum": "ugv", "land": "uav"}
FOLLOW = {  # plausible next steps
    "takeoff": ["searchNum", "goToPoint"], "searchNum": ["goToNum", "ref", "goToPoint",
                                                         "searchNum", "goToUavLoc"],
    "goToPoint": ["goToUavLoc", "searchNum", "goPosition", "ref"],
    "goPosition": ["takeoff", "goToPoint", "searchNum", "goPosition"],
    "goToUavLoc": ["goToPoint", "searchNum", "home"],
    "goToNum": ["searchNum", "goToUavLoc", "home"],
    "home": ["searchNum", "goPosition"], "hold": ["land", "goToPoint", "goPosition"],
    "land": ["goPosition", "goToUavLoc"],
}


def typo(rng: np.random.Generator, text: str, rate: float) -> str:
    """Swap, drop or double one letter in some words of ``text`` (length >= 4)."""
    words = text.split(" ")
    for i, w in enumerate(words):
        if len(w) >= 4 and w.isalpha() and rng.random() < rate:
            j = int(rng.integers(1, len(w) - 1))
            op = int(rng.integers(3))
            if op == 0:
                w = w[:j] + w[j + 1] + w[j] + w[j + 2:]
            elif op == 1:
                w = w[:j] + w[j + 1:]
            else:
                w = w[:j] + w[j] + w[j:]
            words[i] = w
    return " ".join(words)


class Composer:
    def __init__(self, library: CompetencyLibrary, seed: int) -> None:
        self.rng = np.random.default_rng(seed)
        self.g = Generator(library, self.rng)

    def names(self, text: str, robot: str) -> bool:
        """Whether ``text`` names ``robot`` (one of its aliases as a word)."""
        words = set(text.lower().replace(",", " ").split())
        return any(a in words or a + "s" in words for a in self.g.names[robot]) or (
            robot == "ugv" and ("ground robot" in text.lower() or "ground vehicle" in
                                text.lower()))

    def _wrap(self, text: str, robot: str | None) -> str:
        g = self.g
        if robot and (not self.names(text, robot) or g.p(0.15)):
            voc = g.robot(robot)
            return f"{voc}, {text}" if g.p(0.6) else f"{text}, {voc}"
        first = text.split(" ", 1)[0].lower().strip(",")
        two = " ".join(text.split(" ", 2)[:2]).lower().strip(",")
        declarative = first in ("the", "our", "your", "it", "where", "i") or any(
            first in names or two in names for names in g.names.values())
        pre = str(g.pick(WRAP_PRE[:4] + ["ok, ", "hey, ", "now "] if declarative else WRAP_PRE))
        return pre + text + str(g.pick(WRAP_POST))

    def single(self, kind: str) -> dict:
        c = self.g.clause(kind)
        robot = ROBOT_OF[kind] if kind == "goPosition" else None
        if kind in ("home", "hold") and c.tasks:
            robot = c.tasks[0]["robot"]
        category = {"land": "land", "home": "returnToStart", "hold": "hold"}.get(kind, kind)
        if c.refuse or not c.tasks:
            return {"command": self._finish(self._wrap(c.text, robot)), "tasks": [],
                    "category": "refuse"}
        if len(c.tasks) > 1:
            category = "multi"
        return {"command": self._finish(self._wrap(c.text, robot)), "tasks": list(c.tasks),
                "category": category}

    def _finish(self, text: str) -> str:
        text = typo(self.rng, text, 0.04)
        return text[0].upper() + text[1:] if self.g.p(0.6) and text else text

    def sequence(self, n_steps: int) -> dict:
        g = self.g
        kinds = [str(g.pick(list(SIX)))]
        while len(kinds) < n_steps:
            kinds.append(str(g.pick(FOLLOW[kinds[-1] if kinds[-1] in FOLLOW else "takeoff"])))
        clauses: list[Clause] = []
        tasks: list[dict] = []
        prev_robot = None
        for kind in kinds:
            robot = ROBOT_OF.get(kind) or ("ugv" if kind == "ref" else str(g.pick(["uav", "ugv"])))
            same = robot == prev_robot
            c = g.clause(kind, robot)
            while c.refuse:  # a hold without a duration: not a step of a valid sequence
                c = g.clause(kind, robot)
            text = c.text
            if same and g.p(0.5):  # pronoun subject or implicit subject
                for name in g.names[robot] + [robot.upper()]:
                    for det in ("the ", "our ", "your ", ""):
                        if text.startswith(det + name + " "):
                            text = ("it " if g.p(0.6) else "") + text[len(det + name) + 1:]
                            break
                    else:
                        continue
                    break
            if not same and robot == "ugv" and not self.names(text, robot):
                text = f"{g.robot(robot)}, {text}"
            elif not same and robot == "uav" and prev_robot and not self.names(text, robot):
                text = f"{g.robot(robot)}, {text}"
            step_tasks = list(c.tasks)
            if kind == "ref":
                last = tasks[-1] if tasks else None
                if last and last["task"] in ("searchNum", "goToNum"):
                    step_tasks = [{"robot": "ugv", "task": "goToNum",
                                   "params": {"number": last["params"]["number"]}}]
                elif last and last["task"] == "goToPoint" and (
                        " it" in c.text or " its " in c.text):
                    step_tasks = [{"robot": "ugv", "task": "goToUavLoc", "params": {}}]
                elif last and last["task"] in ("goToPoint", "goPosition"):
                    p = last["params"]
                    step_tasks = [{"robot": "ugv", "task": "goPosition",
                                   "params": {"x": p["x"], "y": p["y"]}}]
                else:
                    step_tasks = [{"robot": "ugv", "task": "goToUavLoc", "params": {}}]
            clauses.append(Clause(text, c.label, tuple(step_tasks)))
            tasks.extend(step_tasks)
            prev_robot = robot
        texts = [c.text for c in clauses]
        form = g.rng.random()
        if len(texts) == 2 and form < 0.15 and kinds[0] == "searchNum" and kinds[1] == "goToNum":
            n = tasks[0]["params"]["number"]
            sub = f"{g.robot('uav')} has found {g.num_text(n)}"
            main = texts[1]
            text = (f"once {sub}, {main}" if g.p(0.5) else f"{main} once {sub}") if g.p(0.5) \
                else (f"after {sub}, {main}" if g.p(0.5) else f"{main} after {sub}")
        elif form < 0.3:
            text = "first " + texts[0]
            for t in texts[1:-1]:
                text += str(g.pick([", then ", ", next ", ", after that "])) + t
            finally_ = str(g.pick([", finally ", " and finally ", ", then ", ". Lastly, "]))
            text += finally_ + texts[-1]
        else:
            text = texts[0]
            for t in texts[1:]:
                text += str(g.pick(JOIN)) + t
        return {"command": self._finish(self._wrap(text, None)), "tasks": tasks,
                "category": "multi"}

    def refusal(self) -> dict:
        g = self.g
        r = g.rng.random()
        if r < 0.35:
            c = g.clause("unknown")
        elif r < 0.55:
            c = g.ground_flies()
        else:
            c = g.clause(str(g.pick(["takeoff", "goToPoint", "searchNum", "goPosition",
                                     "goToNum"])), valid=False)
            if not c.refuse:  # takeoff without an altitude cannot be made invalid
                c = g.clause("goToPoint", valid=False)
        text = c.text
        if g.p(0.25):  # a valid step before or after the refused one
            other = g.clause(str(g.pick(list(SIX)))).text
            text = f"{other}, then {text}" if g.p(0.5) else f"{text} and then {other}"
        return {"command": self._finish(self._wrap(text, None)), "tasks": [],
                "category": "refuse"}


def dev_records(library: CompetencyLibrary, seed: int = 1, per_task: int = 50,
                multi: int = 60, refuse: int = 40) -> list[dict]:
    """The dev set: ``per_task`` commands per task, sequences and refusals."""
    comp = Composer(library, seed)
    out = [comp.single(k) for k in SIX for _ in range(per_task)]
    out += [comp.single(k) for k in EXTRA for _ in range(per_task // 2)]
    out += [comp.sequence(2 if comp.g.p(0.6) else 3) for _ in range(multi)]
    out += [comp.refusal() for _ in range(refuse)]
    return out


def training_clauses(library: CompetencyLibrary, seed: int = 0,
                     per_label: int = 600) -> list[tuple[str, str]]:
    """(clause text, label) pairs for the clause classifier."""
    comp = Composer(library, seed)
    g = comp.g
    out: list[tuple[str, str]] = []
    for label, kinds in LABEL_KINDS.items():
        n = per_label * (2 if label in ("UNKNOWN", "NONE") else 1)
        for i in range(n):
            kind = kinds[i % len(kinds)]
            robot = None
            if g.p(0.15) and kind in ROBOT_OF:
                robot = "ugv" if ROBOT_OF[kind] == "uav" else "uav"  # wrong robot: same label
            c = g.clause(kind, robot, valid=g.p(0.85))
            out.append((typo(comp.rng, c.text, 0.03), label))
    for _ in range(per_label // 3):
        c = g.ground_flies()
        out.append((c.text, c.label))
    for _ in range(per_label // 5):
        out.append((str(g.pick(SEARCH_IT)).format(r=g.robot("uav")), "SEARCH"))
    return out
