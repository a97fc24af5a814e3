"""Follow-up commands that lean on the previous plan (the paper's continuous Q&A).

Deterministic, read before the clause classifier, and only when the conversation has a previous
plan (the planner's memory turns):

- ``now the same for number 5`` / ``again with 7`` / ``repeat for (2, 3)``: the previous plan
  with its digits (or points) replaced by the new ones, in order;
- ``the car too`` / ``and the drone as well`` / ``also the rover``: the previous plan's steps
  for the robot named, as that robot does them (a UAV's point becomes a UGV's drive to it, a
  UGV's digit becomes a UAV's search for it), refused where the robot cannot (a UGV asked to
  search, take off or land).

Anything else is left to the parser, which starts the robot of the last step as the implicit
subject ("go back" after the car's drive is the car's).
"""

from __future__ import annotations

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError
from multibot.domain.tasks import Task

SAME_WORDS = frozenset({"same", "again", "repeat", "likewise", "ditto"})
TOO_WORDS = frozenset({"too", "also", "well", "as"})
FILL = frozenset({"now", "and", "then", "please", "the", "your", "our", "do", "for", "with",
                  "it", "that", "this", "thing", "number", "digit", "point", "but", "of",
                  ",", ".", "!", "?", "ok", "okay", "same", "again", "repeat", "likewise",
                  "ditto", "too", "also", "as", "well", "one", "more", "time", "to", "at", "go"})
AS_GROUND = {"goToPoint": "goPosition", "goPosition": "goPosition", "goToNum": "goToNum",
             "returnToStart": "returnToStart", "hold": "hold"}
AS_AERIAL = {"goPosition": "goToPoint", "goToPoint": "goToPoint", "goToNum": "searchNum",
             "searchNum": "searchNum", "returnToStart": "returnToStart", "hold": "hold",
             "takeoff": "takeoff", "land": "land"}


def same_with(context: list[Task], numbers: list, points: list) -> list[Task]:
    """The previous plan with its digits / points replaced, in order."""
    nums, pts = list(numbers), list(points)
    out: list[Task] = []
    changed = False
    for t in context:
        params = dict(t.params)
        if "number" in params and nums:
            params["number"] = nums.pop(0) if len(nums) > 1 else nums[0]
            changed = True
        elif "x" in params and pts:
            x, y, _ = pts.pop(0) if len(pts) > 1 else pts[0]
            params["x"], params["y"] = x, y
            changed = True
        out.append(Task(t.robot, t.task, params))
    if (numbers or points) and not changed:
        raise RefusalError("the previous plan has no digit or point to change")
    return out


def retarget(context: list[Task], robot: str, library: CompetencyLibrary) -> list[Task]:
    """The previous plan's steps, as ``robot`` carries them out."""
    kind = library.robots[robot].kind
    table = AS_GROUND if kind == "ground" else AS_AERIAL
    out: list[Task] = []
    for t in context:
        if t.robot == robot:
            continue
        task = table.get(t.task)
        if task is None or task not in library.robots[robot].tasks:
            raise RefusalError(f"the {robot} cannot do what the {t.robot} did ({t.task})")
        params = {k: v for k, v in t.params.items() if k != "z" or kind == "aerial"}
        out.append(Task(robot, task, params))
    if not out:
        raise RefusalError(f"the {robot} already did the previous plan")
    return out


def follow_up(tokens: list[str], robots: list[str], numbers: list, points: list,
              context: list[Task], library: CompetencyLibrary) -> list[Task] | None:
    """The plan of a follow-up command, or None when ``tokens`` is not one."""
    if not context:
        return None
    words = [t for t in tokens if not t.startswith("<")]
    rest = [w for w in words if w not in FILL and w not in ROBOT_PLACEHOLDER]
    if SAME_WORDS & set(words) and not rest:
        plan = same_with(context, numbers, points)
        return retarget(plan, robots[0], library) if robots else plan
    if robots and TOO_WORDS & set(words) and not rest and not numbers and not points:
        return retarget(context, robots[0], library)
    return None


ROBOT_PLACEHOLDER = frozenset({"drone", "car"})  # canonical robot words of parser pieces
