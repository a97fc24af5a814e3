"""Training pairs for the local model: generated commands and their compact plans (seeded).

Commands come from the template generator of the parser's training data
(``multibot/nlu/compose.py``, ``multibot/nlu/datagen.py``): single tasks (the paper's six and
land / return / hold), sequences of 2-3 steps, and commands to refuse. A value outside a limit
is kept as written in the target (``uav searchNum 12``: validation refuses it with the library's
reason); a capability the robots lack, a ground robot asked to fly, a command with no action
and random characters are ``none``. The held-out sets are never read here.
"""

from __future__ import annotations

import string

from multibot.domain.competency import CompetencyLibrary
from multibot.llm.compact import to_compact
from multibot.nlu.compose import EXTRA, SIX, Composer

# shares of the generated commands
MIX = {"single": 0.48, "sequence": 0.30, "refusal": 0.17, "noise": 0.05}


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


def _noise(comp: Composer) -> str:
    """Random printable characters, or a command piece with no action ("hey drone, thanks")."""
    g = comp.g
    if g.p(0.5):
        size = int(g.rng.integers(1, 40))
        alphabet = string.ascii_letters + string.digits + string.punctuation + " "
        return "".join(alphabet[int(i)] for i in g.rng.integers(0, len(alphabet), size))
    return comp._finish(comp._wrap(g.clause("none").text, None))


def records(library: CompetencyLibrary, seed: int, n: int) -> list[dict]:
    """``n`` distinct ``{"command", "target"}`` pairs (compact text), drawn from ``seed``."""
    comp = Composer(library, seed)
    g = comp.g
    kinds = list(SIX) * 5 + list(EXTRA) * 3
    shares = list(MIX.values())
    seen: dict[str, str] = {}
    attempts = 0
    while len(seen) < n and attempts < n * 20:
        attempts += 1
        draw = g.rng.random()
        if draw < shares[0]:
            rec = comp.single(str(g.pick(kinds)))
            command, tasks = rec["command"], rec["tasks"]
        elif draw < shares[0] + shares[1]:
            rec = comp.sequence(2 if g.p(0.6) else 3)
            command, tasks = rec["command"], rec["tasks"]
        elif draw < shares[0] + shares[1] + shares[2]:
            command, tasks = _refusal(comp)
        else:
            command, tasks = _noise(comp), []
        command = " ".join(command.split())
        if command and command not in seen:
            seen[command] = to_compact(tasks, library)
    return [{"command": c, "target": t} for c, t in seen.items()]
