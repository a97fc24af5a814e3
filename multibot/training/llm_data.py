"""Training pairs for the local model: generated commands and their compact plans (seeded).

Commands come from the template generator of the parser's training data
(``multibot/nlu/compose.py``, ``multibot/nlu/datagen.py``): single tasks (the paper's six and
land / return / hold), sequences of 2-3 steps, two steps joined by a
subordinate word in either written order ("before B, A", "B once A"), commands to refuse, and
the six tasks addressed to vehicles that are not ours ("the submarine dives to 3, 3"). A value
outside a limit is kept as written in the target (``uav searchNum 12``: validation refuses it
with the library's reason); a capability the robots lack, a ground robot asked to fly, a robot
not ours, a command with no action and random characters are ``none``. The model is trained on
what it reads at run time (``CommandReader.text``: normalised, robots by their own names), and
records are distinct in that text. The held-out sets are never read here.
"""

from __future__ import annotations

import re
import string

from multibot.domain.competency import CompetencyLibrary
from multibot.llm.compact import CommandReader, to_compact
from multibot.nlu.compose import EXTRA, FOLLOW, ROBOT_OF, SIX, Composer

# shares of the generated commands
MIX = {"single": 0.42, "sequence": 0.24, "subordinate": 0.08, "refusal": 0.14, "foreign": 0.07,
       "noise": 0.05}
# two steps with the second written first: "before B, A", "B once A" (A runs first)
SUBORDINATE = ("before {b}, {a}", "{a} before {b}", "after {a}, {b}", "{b} after {a}",
               "once {a}, {b}", "{b} once {a}", "when {a}, {b}", "as soon as {a}, {b}",
               "{b}, but first {a}", "first {a}; {b} after that")
# vehicles, animals and people that are not robots of ours (a command to one is refused)
FOREIGN = ("submarine", "boat", "ship", "robot dog", "dog", "helicopter", "plane", "tank",
           "train", "bus", "tractor", "forklift", "bicycle", "motorbike", "humanoid", "robot arm",
           "turtlebot", "satellite", "balloon", "cat", "horse", "person", "taxi", "yacht")


def _refusal(comp: Composer) -> tuple[str, list[dict]]:
    """(command, target tasks) of a command to refuse; no tasks: ``none``."""
    g = comp.g
    r = g.rng.random()
    tasks: list[dict] = []
    if r < 0.35:
        c = g.clause("unknown")
    elif r < 0.55:
        c = g.ground_flies()
    else:
        kind = str(g.pick(["takeoff", "goToPoint", "searchNum", "goPosition", "goToNum",
                           "hold"]))
        c = g.clause(kind, valid=False)
        if not c.refuse:  # takeoff without an altitude cannot be made invalid
            c = g.clause("goToPoint", valid=False)
        tasks = list(c.tasks)
    text = c.text
    if g.p(0.25):  # a valid step before or after the refused one
        other = g.clause(str(g.pick(list(SIX))))
        if g.p(0.5):
            text = f"{other.text}, then {text}"
            tasks = list(other.tasks) + tasks if tasks else []
        else:
            text = f"{text} and then {other.text}"
            tasks = tasks + list(other.tasks) if tasks else []
    return comp._finish(comp._wrap(text, None)), tasks


def _subordinate(comp: Composer) -> tuple[str, list[dict]]:
    """Two steps of different robots joined by a subordinate word, in either written order."""
    g = comp.g
    first = str(g.pick(list(SIX)))
    second = str(g.pick([k for k in FOLLOW.get(first, SIX) if k in SIX] or list(SIX)))
    a, b = g.clause(first, ROBOT_OF[first]), g.clause(second, ROBOT_OF[second])
    text = str(g.pick(SUBORDINATE)).format(a=a.text, b=b.text)
    return comp._finish(text), [*a.tasks, *b.tasks]


def _foreign(comp: Composer) -> str:
    """A command of one of the six tasks addressed to a vehicle that is not ours."""
    g = comp.g
    kind = str(g.pick(list(SIX)))
    robot = ROBOT_OF[kind]
    c = g.clause(kind, robot)
    other = str(g.pick(FOREIGN))
    text = c.text
    for name in sorted(g.names[robot] + [robot.upper()], key=len, reverse=True):
        hit = re.search(rf"\b{re.escape(name)}\b", text, flags=re.IGNORECASE)
        if hit:
            text = text[:hit.start()] + other + text[hit.end():]
            break
    else:
        text = f"the {other}, {text}" if g.p(0.5) else f"{text}, {other}"
    # the other robot must not be named anywhere else in it ("... under the drone")
    for name in g.names["uav"] + g.names["ugv"]:
        text = re.sub(rf"\b{re.escape(name)}\b", other, text, flags=re.IGNORECASE)
    return comp._finish(text)


def _noise(comp: Composer) -> str:
    """Random printable characters, or a command piece with no action ("hey drone, thanks")."""
    g = comp.g
    if g.p(0.5):
        size = int(g.rng.integers(1, 40))
        alphabet = string.ascii_letters + string.digits + string.punctuation + " "
        return "".join(alphabet[int(i)] for i in g.rng.integers(0, len(alphabet), size))
    return comp._finish(comp._wrap(g.clause("none").text, None))


def records(library: CompetencyLibrary, seed: int, n: int) -> list[dict]:
    """``n`` ``{"command", "text", "target"}`` records, drawn from ``seed``: the command, what
    the model reads of it (``CommandReader``; distinct between records) and the compact plan."""
    reader = CommandReader(library)
    comp = Composer(library, seed)
    g = comp.g
    kinds = list(SIX) * 5 + list(EXTRA) * 3
    shares = list(MIX.values())
    seen: dict[str, tuple[str, str]] = {}
    attempts = 0
    while len(seen) < n and attempts < n * 20:
        attempts += 1
        draw = g.rng.random()
        if draw < shares[0]:
            rec = comp.single(str(g.pick(kinds)))
            command, tasks = rec["command"], rec["tasks"]
        elif draw < sum(shares[:2]):
            rec = comp.sequence(2 if g.p(0.6) else 3)
            command, tasks = rec["command"], rec["tasks"]
        elif draw < sum(shares[:3]):
            command, tasks = _subordinate(comp)
        elif draw < sum(shares[:4]):
            command, tasks = _refusal(comp)
        elif draw < sum(shares[:5]):
            command, tasks = _foreign(comp), []
        else:
            command, tasks = _noise(comp), []
        command = " ".join(command.split())
        text = reader.text(command)
        if text and text not in seen:
            seen[text] = (command, to_compact(tasks, library))
    return [{"command": c, "text": text, "target": t} for text, (c, t) in seen.items()]
