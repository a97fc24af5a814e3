"""The semantic parser: a command -> task codes (normalise, slots, segment, classify, resolve).

Pipeline: ``normalize`` (spelling, number words) -> ``slots`` (points, altitudes, digits as
placeholders) -> ``segment`` (pieces in execution order) -> the learned clause classifier
(``intent``, MiniLM + softmax regression: the part that generalises to unseen phrasing) ->
resolution here (deterministic): pieces without an action lend their robot name or values to
their neighbours, each action gets its robot (named in the piece, else the previous step's,
else the one that has that skill), references ("go there", "once it has found it") take their
value from the step they refer to, and a ground robot asked to fly is refused.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError
from multibot.domain.tasks import Task
from multibot.nlu.intent import ClauseClassifier
from multibot.nlu.normalize import Normalizer
from multibot.nlu.segment import segment
from multibot.nlu.slots import Slots, canonical_text, extract, placeholder_kind

AERIAL_WORDS = frozenset({"fly", "flies", "flying", "flew", "hover", "hovers", "hovering",
                          "soar", "soars", "climb", "climbs", "climbing", "ascend", "ascends",
                          "airborne", "takeoff"})
LIFT_VERBS = frozenset({"take", "takes", "taking", "took", "lift", "lifts", "lifting"})
OBJECT_CUES = frozenset({"under", "underneath", "below", "beneath", "to", "where", "of", "reach",
                         "reaches", "with", "meet", "meets", "toward", "towards", "near"})
VOCATIVE_WORDS = frozenset({"drone", "car", "the", "our", "your", "my", "hey", "hi", "ok", "okay",
                            "hello", "dear", "you", "please", "now", "too", "also", "robot"})
MOTION_WORDS = frozenset({"go", "goes", "drive", "drives", "move", "moves", "head", "heads",
                          "travel", "travels", "navigate", "navigates", "reach", "reaches",
                          "proceed", "proceeds", "roll", "rolls", "ride", "rides"})
NEGATIONS = frozenset({"not", "never", "dont", "without"})
DETERMINERS = frozenset({"the", "our", "your", "my", "a", "this", "that"})
PRONOUNS = frozenset({"it", "its", "itself"})
DEFAULT_ROBOT = {"TAKEOFF": "uav", "POINT": "uav", "SEARCH": "uav", "NUMGO": "ugv",
                 "UNDER": "ugv", "REF": "ugv"}
CANON_NAME = {"uav": "drone", "ugv": "car"}


@dataclass
class Piece:
    tokens: list[str]
    text: str = ""
    label: str = "NONE"
    prob: float = 1.0
    scores: dict[str, float] = field(default_factory=dict)  # every label's probability
    robots: list[str] = field(default_factory=list)  # robot names mentioned, in order
    objects: list[str] = field(default_factory=list)  # those after a preposition ("under it")
    points: list[tuple[float, float, float | None]] = field(default_factory=list)
    altitudes: list[float] = field(default_factory=list)
    numbers: list[float | int] = field(default_factory=list)
    aerial: bool = False
    robot: str | None = None
    explicit: bool = False


class SemanticParser:
    """``parse(command) -> list[Task]`` (unvalidated) or a ``RefusalError`` with a reason."""

    def __init__(self, library: CompetencyLibrary, classifier: ClauseClassifier | None = None,
                 *, min_confidence: float = 0.0) -> None:
        self.library = library
        self._classifier = classifier
        self.min_confidence = min_confidence
        aliases = {r: {a.lower() for a in spec.aliases} | {r} for r, spec in library.robots.items()}
        self.normalizer = Normalizer({a for names in aliases.values() for a in names})
        self._alias: dict[tuple[str, ...], str] = {}
        for r, names in aliases.items():
            for a in names:
                self._alias[tuple(a.split())] = r

    @property
    def classifier(self) -> ClauseClassifier:
        if self._classifier is None:
            self._classifier = ClauseClassifier.load()
        return self._classifier

    # -- stage 1: deterministic preparation ----------------------------------------------------
    def pieces(self, command: str) -> list[Piece]:
        """Pieces of ``command`` in execution order, with robot names and slot values."""
        masked, slots = extract(self.normalizer.tokens(command))
        return [self._piece(toks, slots) for toks in segment(masked)]

    def _piece(self, toks: list[str], slots: Slots) -> Piece:
        piece = Piece(toks)
        words: list[str] = []
        i = 0
        while i < len(toks):
            for n in (2, 1):
                key = tuple(t[:-1] if n == 1 and t.endswith("s") and tuple([t[:-1]]) in
                            self._alias and tuple([t]) not in self._alias else t
                            for t in toks[i:i + n])
                if len(key) == n and key in self._alias:
                    piece.robots.append(self._alias[key])
                    if words and (words[-1] in OBJECT_CUES or (
                            len(words) > 1 and words[-1] in DETERMINERS
                            and words[-2] in OBJECT_CUES)):
                        piece.objects.append(self._alias[key])
                    words.append(CANON_NAME.get(self._alias[key], self._alias[key]))
                    i += n
                    break
            else:
                tok = toks[i]
                kind = placeholder_kind(tok)
                if kind == "p":
                    piece.points.append(slots.points[tok])
                elif kind == "a":
                    piece.altitudes.append(slots.altitudes[tok])
                elif kind == "n":
                    piece.numbers.append(slots.numbers[tok])
                if tok in AERIAL_WORDS or (tok == "off" and words and words[-1] in LIFT_VERBS):
                    piece.aerial = True
                words.append(tok)
                i += 1
        piece.text = canonical_text(words)
        return piece

    # -- stage 2: learned clause classes -------------------------------------------------------
    def classify(self, pieces: list[Piece]) -> None:
        """Labels from the learned classifier; a piece that only names a robot is a vocative."""
        texts = [p.text for p in pieces]
        full = getattr(self.classifier, "probabilities", None)
        if full is not None and texts:
            labels = self.classifier.labels
            for piece, row in zip(pieces, full(texts), strict=True):
                piece.scores = {lab: float(v) for lab, v in zip(labels, row, strict=True)}
                piece.label = max(piece.scores, key=piece.scores.__getitem__)
                piece.prob = piece.scores[piece.label]
        else:
            for piece, (label, prob) in zip(pieces, self.classifier.predict(texts), strict=True):
                piece.label, piece.prob, piece.scores = label, prob, {label: prob}
        for piece in pieces:
            if piece.robots and set(piece.text.split()) <= VOCATIVE_WORDS:
                piece.label, piece.prob = "NONE", 1.0
            if NEGATIONS & set(piece.tokens):  # "do not take off": not a step to carry out
                piece.label, piece.prob = "NEGATED", 1.0

    # -- stage 3: deterministic resolution -----------------------------------------------------
    def parse(self, command: str) -> list[Task]:
        pieces = self.pieces(command)
        if not pieces:
            raise RefusalError("the command is empty")
        self.classify(pieces)
        return self.resolve(pieces)

    def resolve(self, pieces: list[Piece]) -> list[Task]:
        for p in pieces:
            if p.label == "UNKNOWN":
                raise RefusalError(f"no robot has the skill asked for in {p.text!r}")
            if p.prob < self.min_confidence:
                raise RefusalError(f"not understood: {p.text!r}")
        actions = self._merge(pieces)
        if not actions:
            raise RefusalError("the command asks for no task the robots know")
        self._assign_robots(actions)
        return self._tasks(actions)

    def _merge(self, pieces: list[Piece]) -> list[Piece]:
        """Fold pieces without an action into their neighbours."""
        actions: list[Piece] = []
        pending: list[Piece] = []
        vocative_back: list[tuple[int, str]] = []
        pieces = [p for p in pieces if p.label != "NEGATED"]
        for idx, p in enumerate(pieces):
            if p.label != "NONE":
                for q in pending:  # values and names said before the action
                    p.points += q.points
                    p.altitudes += q.altitudes
                    p.numbers += q.numbers
                    if q.robots:  # a vocative names the subject: "car, go under the drone"
                        p.robots = q.robots[:1] + p.robots
                pending = []
                actions.append(p)
                continue
            later_action = any(q.label != "NONE" for q in pieces[idx + 1:])
            if actions and (p.points or p.altitudes or p.numbers):
                last = actions[-1]
                last.points += p.points
                last.altitudes += p.altitudes
                last.numbers += p.numbers
                if p.robots:
                    vocative_back.append((len(actions), p.robots[0]))
            elif later_action:
                pending.append(p)
            elif p.robots and actions:
                vocative_back.append((len(actions), p.robots[0]))
            elif p.altitudes:  # "climb to 5 m" alone: a takeoff to that altitude
                p.label = "TAKEOFF"
                actions.append(p)
        for upto, robot in vocative_back:  # "fly to (4, 4), drone": name the steps before it
            for a in reversed(actions[:upto]):
                if a.robots:
                    break
                a.robots = [robot]
        # an altitude alone after a takeoff / flight is its altitude ("lift off and climb to 3 m")
        merged: list[Piece] = []
        for a in actions:
            prev = merged[-1] if merged else None
            if (prev is not None and not a.points and not a.numbers and a.altitudes
                    and a.label in ("TAKEOFF", "POINT")
                    and (not a.robots or not prev.robots or a.robots == prev.robots)
                    and prev.label in ("TAKEOFF", "POINT") and not prev.altitudes
                    and not (prev.points and prev.points[0][2] is not None)):
                prev.altitudes += a.altitudes
                prev.robots = prev.robots or a.robots  # "the rover climbs to 8 m after takeoff"
                continue
            merged.append(a)
        return merged

    def _assign_robots(self, actions: list[Piece]) -> None:
        current: str | None = None
        for a in actions:
            robot = None
            subjects = [r for r in a.robots if r not in a.objects]
            if a.label == "UNDER":  # the aerial robot named is the object: "under the drone"
                if subjects:  # "the car goes under the drone"; "the drone goes under the car"
                    robot = next((r for r in subjects if self._kind(r) == "ground"), subjects[0])
                elif any(self._kind(r) == "ground" for r in a.robots):
                    robot = current or "uav"  # "bring it to the car": not the car that moves
                elif current and self._kind(current) == "ground":
                    robot = current
            elif a.robots:
                robot = (subjects or a.robots)[0]
            a.explicit = robot is not None
            a.robot = robot or current or DEFAULT_ROBOT.get(a.label, "uav")
            current = a.robot

    def _tasks(self, actions: list[Piece]) -> list[Task]:
        tasks: list[Task] = []
        for i, a in enumerate(actions):
            later = actions[i + 1:]
            new = self._action_tasks(a, tasks, later)
            if a.label == "REF" and new and tasks and new == tasks[-1:]:
                continue  # "the car to ... drive to it": one reference, said twice
            tasks.extend(new)
        if not tasks:
            raise RefusalError("the command asks for no task the robots know")
        return tasks

    def _kind(self, robot: str) -> str:
        spec = self.library.robots.get(robot)
        return spec.kind if spec else "ground"

    def _action_tasks(self, a: Piece, done: list[Task], later: list[Piece]) -> list[Task]:
        robot = a.robot or "uav"
        ground = self._kind(robot) == "ground"
        if ground and (a.label == "TAKEOFF" or (a.aerial and a.label in ("POINT", "NUMGO")
                                                 and "uav" not in a.robots)):
            raise RefusalError(f"the {robot} is a ground robot and cannot fly")
        label = a.label
        if ground and label == "SEARCH" and MOTION_WORDS & set(a.tokens) and a.scores.get(
                "NUMGO", 0.0) >= 0.2:
            label = "NUMGO"  # "car, go to the location of digit 3": the ground robot's reading
        if label == "POINT" and not a.points:
            if len(a.numbers) >= 2:
                a.points = [(float(a.numbers[0]), float(a.numbers[1]), None)]
            elif a.numbers:
                label = "NUMGO"
            else:
                label = "REF"
        if label in ("SEARCH", "NUMGO") and a.points:  # "find 1, 2 and 3": not a point
            a.numbers = [v for p in a.points for v in p if v is not None] + a.numbers
        if label == "TAKEOFF" and not a.altitudes and len(a.numbers) == 1:
            a.altitudes = [float(a.numbers[0])]  # "take off to 6": the altitude [m]
        if label == "POINT" and a.points and a.points[0][2] is None and not a.altitudes and len(
                a.numbers) == 1:
            a.altitudes = [float(a.numbers[0])]  # "fly to (3, 4) at 5": the altitude [m]
        if label == "TAKEOFF":
            altitude = {"altitude": a.altitudes[0]} if a.altitudes else {}
            return [Task(robot, "takeoff", altitude)]
        if label == "POINT":
            x, y, z = a.points[0]
            if z is None and a.altitudes:
                z = a.altitudes[0]
            params: dict[str, float] = {"x": x, "y": y}
            if z is not None:
                params["z"] = z
            return [Task(robot, "goPosition" if ground else "goToPoint", params)]
        if label == "SEARCH":
            if not a.numbers:
                if done and done[-1].task == "searchNum":
                    return []  # "once it has found it": the search already asked for
                if later and later[0].label == "SEARCH" and later[0].numbers:
                    return []  # "scout the area and locate digit 6": one search
                nxt = next((q.numbers for q in later if q.numbers), None)
                if not nxt:
                    raise RefusalError("which number should be searched for?")
                a.numbers = nxt[:1]
            return [Task(robot, "searchNum", {"number": n}) for n in a.numbers]
        if label == "NUMGO":
            if not a.numbers:
                ref = self._last_number(done)
                if ref is None:
                    raise RefusalError("which number should the robot go to?")
                a.numbers = [ref]
            return [Task(robot, "goToNum", {"number": n}) for n in a.numbers]
        if label == "UNDER":
            if not ground:
                raise RefusalError(f"the {robot} cannot go to the point under the UAV")
            return [Task(robot, "goToUavLoc", {})]
        if label == "REF":
            for t in reversed(done):
                if t.task in ("searchNum", "goToNum"):
                    return [Task(robot, "goToNum", dict(t.params))]
                if ground and t.task == "goToPoint" and PRONOUNS & set(a.tokens):
                    return [Task(robot, "goToUavLoc", {})]  # "the car goes to it": the UAV
                if t.task in ("goToPoint", "goPosition"):
                    p = {"x": t.params["x"], "y": t.params["y"]}
                    return [Task(robot, "goPosition" if ground else "goToPoint", p)]
            if ground:
                return [Task(robot, "goToUavLoc", {})]
            raise RefusalError("where should the robot go?")
        raise RefusalError(f"not understood: {a.text!r}")

    @staticmethod
    def _last_number(done: list[Task]) -> float | int | None:
        for t in reversed(done):
            if "number" in t.params:
                return t.params["number"]
        return None
