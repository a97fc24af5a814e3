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

from dataclasses import dataclass, field, replace

from multibot.domain.competency import CompetencyLibrary
from multibot.domain.errors import RefusalError
from multibot.domain.fleet import robot_type
from multibot.domain.tasks import Task, without_repeats
from multibot.nlu.datagen import template_words
from multibot.nlu.discourse import (
    ALARM_NOUNS,
    is_correction,
    is_group_call,
    is_hypothetical,
    is_manner,
    is_report,
    is_situation,
    is_small_talk,
    is_state,
    is_stay,
    is_talk,
    robot_state,
    sentence_chunks,
    takes_back,
)
from multibot.nlu.document import marked_not_to_run
from multibot.nlu.fleet import fleet_plan, fleet_tokens
from multibot.nlu.followup import FILL, TOO_WORDS, follow_up, retarget
from multibot.nlu.guards import (
    ADJECTIVES,
    FILLER_WORDS,
    NUMBER,
    content_words,
    foreign_agent,
    unreadable,
)
from multibot.nlu.intent import ClauseClassifier
from multibot.nlu.normalize import TASK_CODES, Normalizer, index_value
from multibot.nlu.pasted import pasted_tasks
from multibot.nlu.segment import segment
from multibot.nlu.slots import UNIT_WORDS, Slots, canonical_text, extract, placeholder_kind

AERIAL_WORDS = frozenset({"fly", "flies", "flying", "flew", "hover", "hovers", "hovering",
                          "launch", "launches",
                          "soar", "soars", "climb", "climbs", "climbing", "ascend", "ascends",
                          "airborne", "takeoff"})
LIFT_VERBS = frozenset({"take", "takes", "taking", "took", "lift", "lifts", "lifting"})
# words after which a robot's name is the object of the action, not who does it ("drive under
# the drone"); "with" is not one: "goToUavLoc with the ugv" names who does it
OBJECT_CUES = frozenset({"under", "underneath", "below", "beneath", "to", "where", "of", "reach",
                         "reaches", "meet", "meets", "toward", "towards", "near"})
VOCATIVE_WORDS = frozenset({"drone", "car", "the", "our", "your", "my", "hey", "hi", "ok", "okay",
                            "hello", "dear", "you", "please", "now", "too", "also", "robot"}
                           | ADJECTIVES)
MOTION_WORDS = frozenset({"go", "goes", "drive", "drives", "move", "moves", "head", "heads",
                          "travel", "travels", "navigate", "navigates", "reach", "reaches",
                          "proceed", "proceeds", "roll", "rolls", "ride", "rides"})
NEGATIONS = frozenset({"not", "never", "dont", "without"})
DETERMINERS = frozenset({"the", "our", "your", "my", "a", "this", "that"})
PRONOUNS = frozenset({"it", "its", "itself"})
DEFAULT_ROBOT = {"TAKEOFF": "uav", "POINT": "uav", "SEARCH": "uav", "NUMGO": "ugv",
                 "UNDER": "ugv", "REF": "ugv", "LAND": "uav", "HOME": "uav", "HOLD": "uav"}
# A task code typed as a verb: the words the classifier sees, and the robot it implies.
CODE_WORDS = {"takeoff": ("takeoff", "uav"), "gotopoint": ("go to point", "uav"),
              "searchnum": ("search for number", "uav"), "goposition": ("go to position", "ugv"),
              "gotouavloc": ("go under the drone", "ugv"), "gotonum": ("go to number", "ugv"),
              "returntostart": ("return to the start", None), "rtl": ("return to launch", None),
              "waypoint": ("go to point", None), "setpoint": ("go to point", None),
              "land": ("land", None), "hold": ("hold", None)}
SUBJECT_VERBS = frozenset({"fly", "flies", "go", "goes", "drive", "drives", "move", "moves",
                           "dive", "dives", "walk", "walks", "run", "runs", "swim", "swims",
                           "sail", "sails", "search", "searches", "find", "finds", "look", "looks",
                           "take", "takes", "land", "lands", "return", "returns", "head", "heads",
                           "travel", "travels", "roll", "rolls", "hover", "hovers", "navigate",
                           "navigates", "climb", "climbs", "rise", "rises", "reach", "reaches",
                           "proceed", "proceeds", "wait", "waits", "crawl", "crawls", "jump",
                           "jumps", "ride", "rides", "arrive", "arrives", "should", "must",
                           "will", "can", "needs", "has", "is"})
AUXILIARIES = frozenset({"should", "must", "will", "can", "needs", "has", "is"})
SPLIT_CUES = OBJECT_CUES | {"with", "from", "behind", "beside", "by", "for", "follow", "follows",
                            "over", "above", "around", "than", "and", "like", "next", "using",
                            "use", "have", "let", "make", "send", "get", "bring", "tell", "ask"}
RELATIVE_WORDS = frozenset({"north", "south", "east", "west", "northeast", "northwest",
                            "southeast", "southwest", "forward", "forwards", "backward",
                            "backwards", "leftward", "leftwards", "rightward", "rightwards",
                            "sideways", "higher", "lower"})
SIDE_WORDS = frozenset({"left", "right"})
LENGTH_UNITS = UNIT_WORDS | {"feet", "foot", "ft", "yards", "cm", "km"}
MOVE_VERBS = frozenset({"go", "goes", "move", "moves", "fly", "flies", "drive", "drives", "turn",
                        "turns", "veer", "veers", "step", "steps", "shift", "shifts", "slide",
                        "slides", "strafe", "strafes", "head", "heads", "steer", "steers"})
DESTINATION_CUES = frozenset({"to", "towards", "toward", "into", "onto", "at", "until"})
TRAILING_WORDS = frozenset({"please", "now", "pls", "asap", "immediately", ".", "!", "?", ","})


def dangling(tokens: list[str]) -> bool:
    """The piece ends on "to" (or "towards", "at"...): where to is missing ("car, drive to")."""
    kept = [t for t in tokens if t not in TRAILING_WORDS]
    return bool(kept) and kept[-1] in DESTINATION_CUES


def ends_motion(token: str) -> bool:
    """After "go right": the end of a clause or a distance, not "right under it" / "right to 3"."""
    return token in ("", "by", "then", "and", ",", ".", ";") or token in LENGTH_UNITS or \
        token.replace(".", "", 1).isdigit()


STRAIGHT_WORDS = frozenset({"forward", "forwards", "backward", "backwards", "ahead", "back", "up",
                            "down"})


POINT_NOUNS = frozenset({"point", "position", "coordinates", "location", "waypoint", "spot"})
# Task codes that, typed as the verb, fix the task ("goToNum" alone is no goToUavLoc); a point
# task may become the other robot's point task, a digit task the other robot's digit task.
STRICT_CODES = {"gotopoint": "goToPoint", "searchnum": "searchNum", "goposition": "goPosition",
                "gotouavloc": "goToUavLoc", "gotonum": "goToNum", "returntostart": "returnToStart"}
CODE_CLASS = {"goToPoint": {"goToPoint", "goPosition"}, "goPosition": {"goToPoint", "goPosition"},
              "searchNum": {"searchNum", "goToNum"}, "goToNum": {"searchNum", "goToNum"},
              "goToUavLoc": {"goToUavLoc"}, "returnToStart": {"returnToStart"}}
# an altitude for the whole flight: "... the whole time", "throughout"
FLIGHT_LEVEL = frozenset({"whole", "throughout", "entire", "constant", "all"})
SEARCH_VERBS = frozenset({"look", "looks", "search", "searches", "find", "finds", "locate",
                          "locates", "seek", "seeks", "scan", "scans", "hunt", "hunts"})
HOLD_CUES = frozenset({"remain", "remains", "stay", "stays", "stationary", "hold", "holds", "wait",
                       "waits", "hover", "hovers", "hovering", "keep", "keeps", "still"})
# the rest of a cleft that names who does it ("... is what the UAV has to do", "that's the task
# for the rover")
CLEFT_WORDS = frozenset({"what", "is", "needs", "need", "has", "have", "to", "do", "must",
                         "should", "task", "job", "that", "for", "it", "the", "mission", "turn",
                         "next", "now", "your", "its"})
ORDINALS = frozenset({"second", "third", "fourth", "fifth", "2nd", "3rd", "4th", "5th", "other",
                      "another"})
CLIMB_VERBS = frozenset({"climb", "climbs", "rise", "rises", "ascend", "ascends", "descend",
                         "descends", "get", "gets", "come", "comes"})
LIFTED = frozenset({"off", "takeoff", "launch", "launches", "airborne"})  # words of a takeoff


def _is_length(tokens: list[str]) -> bool:
    """``tokens`` begin with a number and a unit of length ("2 meters")."""
    return len(tokens) == 2 and tokens[0].replace(".", "", 1).isdigit() and \
        tokens[1] in LENGTH_UNITS


COMPASS = frozenset({"north", "south", "east", "west", "northeast", "northwest", "southeast",
                     "southwest"})
PLACE_NOUNS = frozenset({"corner", "side", "edge", "part", "end", "area", "quadrant", "wall",
                         "half", "border", "boundary", "zone", "sector"})


def relative_words(tokens: list[str]) -> set[str]:
    """Words of a move relative to the robot ("go north", "move forward"); a compass word that
    names a place of the arena ("the north-east corner", "to the south-west") is not one."""
    found = set()
    for i, t in enumerate(tokens):
        if t not in RELATIVE_WORDS:
            continue
        before = tokens[i - 1] if i else ""
        after = tokens[i + 1] if i + 1 < len(tokens) else ""
        if t in COMPASS and (before in ("the", "its", "far") or after in PLACE_NOUNS):
            continue
        found.add(t)
    return found


def relative_turns(tokens: list[str]) -> set[str]:
    """Directions relative to the robot: "3 m to the left", "go right", "left by 2", "2 m up"."""
    found = set()
    for i, t in enumerate(tokens):
        before = tokens[i - 1] if i else ""
        after = tokens[i + 1] if i + 1 < len(tokens) else ""
        if t in SIDE_WORDS and (before in ("the", "your", "its") and i > 1 and tokens[i - 2] == "to"
                                or before in LENGTH_UNITS or after == "by"
                                or before in MOVE_VERBS and ends_motion(after)):
            found.add(t)
        elif t in ("up", "down") and _is_length(tokens[i + 1:i + 3]) and not (
                MOVE_VERBS | CLIMB_VERBS) & set(tokens[max(0, i - 2):i]):
            continue  # "drone: up 5 m": a takeoff to 5 m ("go up 5 m": by how much)
        elif t == "up" and before in LENGTH_UNITS and ")" in tokens[max(0, i - 6):i]:
            continue  # "over the spot (3, 2), seven metres up": the altitude there
        elif t in STRAIGHT_WORDS and (before in LENGTH_UNITS or _is_length(tokens[i + 1:i + 3])):
            lift = [j for j in range(max(0, i - 6), i) if tokens[j] in LIFTED]
            if t == "up" and lift and not MOVE_VERBS & set(tokens[lift[-1]:i]):
                continue  # "lift off, 6 m up": the altitude of the takeoff ("and go 2 m up": no)
            found.add(t)  # "2 m up", "go forward 2 meters": by how much, not to where
    return found


NONE_WORDS = FILLER_WORDS | frozenset("""target desired commanded pose settle settles
stabilise stabilize level
number numbers digit digits landmark landmarks marker sign sticker altitude height elevation
level point position coordinates coordinate location spot place meters metres meter metre m
high seconds second sec secs minutes minute min x y z keep maintain hold stay remain climb
rise hover there here same look see check up descend descends down""".split())
CARRY_VERBS = frozenset({"bring", "brings", "carry", "carries", "deliver", "delivers", "fetch",
                         "fetches", "move", "moves", "push", "pushes", "pick", "picks", "grab",
                         "grabs", "lift", "lifts", "drag", "drags", "take", "takes"})
PARTICLES = frozenset({"off", "on", "in", "into", "out", "down", "away", "onto"})  # "drone off"
# Verbs of things no robot here does: a piece with one is refused whatever its class.
NEVER_TASK_VERBS = frozenset("""
follow follows following chase chases chasing attack attacks attacking hit hits ram rams crash
crashes push pushes pushing carry carries carrying tow tows deliver delivers photograph
photographs film films record records spray sprays paint paints painting dig digs digging grab
grabs pick picks drop drops shoot shoots honk honks sing sings dance dances flip flips spin
spins rotate rotates orbit orbits circle circles patrol patrols dock docks charge charges
recharge recharges open opens close closes destroy destroys kill kills explode explodes
switch switches reboot reboots restart restarts calibrate calibrates
""".split())
def never_task(token: str, english: frozenset[str]) -> bool:
    """``token`` is a never-task verb, or a typo of one that is no English word ("attaacks")."""
    if token in NEVER_TASK_VERBS:
        return True
    if len(token) < 5 or not token.isalpha() or token in english:
        return False
    splits = [(token[:i], token[i:]) for i in range(len(token) + 1)]
    variants = {a + b[1:] for a, b in splits if b} | {
        a + b[1] + b[0] + b[2:] for a, b in splits if len(b) > 1}
    return bool(variants & NEVER_TASK_VERBS)


LAND_CUES = frozenset({"land", "lands", "landing", "landed", "touch", "touches", "descend",
                       "descends", "down"})
TAKEOFF_CUES = frozenset({"takeoff", "take", "takes", "lift", "lifts", "launch", "launches",
                          "airborne", "leave", "leaves", "leaving", "up", "ascend", "ascends",
                          "climb", "climbs", "rise", "rises"})
UNDER_CUES = frozenset({"under", "underneath", "below", "beneath"})
REF_WORDS = frozenset({"it", "there", "here", "that", "its"})
POINTING = frozenset({"right", "directly", "exactly", "just", "like", "!", ",", ".", "straight"})
VERB_BEFORE = frozenset({"you", "please", "can", "could", "should", "must", "to", "and", "then",
                         "now", "kindly", "first"})
VERB_NOUNS = frozenset({"position", "place", "spot", "locate", "park"})
MOTION_FILLERS = frozenset({"go", "goes", "get", "gets", "come", "comes", "to", "be", "over",
                            "want",
                            "wants", "need", "needs", "like", "let"})
NUMBER_WORDS = frozenset({"number", "numbers", "digit", "digits", "landmark", "landmarks",
                          "marker", "sticker", "sign"})
POLITE = frozenset({"please", "pls", "plz", "kindly", "thanks", "thank", "now", "ok", "okay",
                    "hey", "hi", "at", "the", "a", "an", "just", "then", "and", "also", "too"})
ALSO_PIECE = (FILL | TOO_WORDS | POLITE) - {"same", "again", "repeat"}  # "and the car as well"
VALUE_WORDS = frozenset({"the", "at", "and", "then", "also", "too", "number", "numbers",
                         "digit", "digits", "point", "points", "position", "coordinates",
                         "coordinate", "coords", "pos", "grid", "location", "spot", "place",
                         "landmark", "marker", "of", "please", "now", "finally", "next", "again",
                         "as", "well", "a", "same", "for", "with", "over", "out"})
CLIMB_WORDS = frozenset({"descend", "descends", "down", "climb", "climbs", "rise", "rises",
                         "ascend", "ascends", "up", "go", "goes", "fly", "flies", "get", "gets",
                         "altitude", "height"})
CANON_NAME = {"uav": "drone", "ugv": "car"}
JOIN_WORDS = frozenset({"and", "&", "plus"})
DONE_WORDS = frozenset({"done", "skip", "skipped", "cancelled", "canceled", "already", "completed",
                        "finished"})  # an aside that says a step is not to be done
STILL_WORDS = frozenset({"nothing", "nobody", "anything", "yet", "stay", "stays", "keep", "remain",
                         "where"})  # after a take-back: nothing is to be done
JOINED = "<and>"  # the "and" between two robots that are one subject
# Tokens after which a clause, and so its subject, begins
CLAUSE_OPENERS = frozenset({",", ".", ";", ":", "!", "?", "then", "and", "now", "first", "please",
                            "let", "have", "get", "make", "tell", "ok", "okay", "so", "next"})
GROUP_SUBJECT = frozenset({"both", "all", "each", "together", "two"})
GROUP_PAIRS = frozenset({("both", "robots"), ("both", "of"), ("all", "robots"), ("all", "of"),
                         ("every", "robot"), ("each", "robot"), ("two", "robots"),
                         ("you", "both"), ("you", "two"), ("both", "vehicles"),
                         ("all", "vehicles")})
ROBOT_WORDS = frozenset(CANON_NAME.values())  # robots' names as pieces' words have them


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
    durations: list[float] = field(default_factory=list)  # [s]
    aerial: bool = False
    robot: str | None = None
    explicit: bool = False
    surface: str = ""  # the piece as the operator wrote it (values as typed), for refusals
    implied: str | None = None  # the robot a task-code verb implies (goPosition: ugv)
    words: list[str] = field(default_factory=list)  # tokens with robot names canonical
    reported: bool = False  # tells what is done ("the drone already found 5"): no step
    purpose: bool = False  # states the mission's purpose: context where other steps follow
    code: str | None = None  # a task code typed as the verb ("goToPoint x=3"): what it must be
    joint: list[str] = field(default_factory=list)  # robots that each do it ("drone and car ...")

    @property
    def valued(self) -> bool:
        return bool(self.points or self.numbers or self.altitudes or self.durations)

def _words_of(p: Piece) -> list[str]:
    return [w for w in p.words if w.isalpha()]


class SemanticParser:
    """``parse(command) -> list[Task]`` (unvalidated) or a ``RefusalError`` with a reason."""

    def __init__(self, library: CompetencyLibrary, classifier: ClauseClassifier | None = None,
                 *, min_confidence: float = 0.0) -> None:
        self.library = library
        self._classifier = classifier
        self.min_confidence = min_confidence
        aliases = {r: {a.lower() for a in spec.aliases} | {r} for r, spec in library.robots.items()}
        names = {a for group in aliases.values() for a in group}
        self.normalizer = Normalizer(names | {w for w in NONE_WORDS if len(w) >= 5}, names)
        self._alias: dict[tuple[str, ...], str] = {}
        for r, names in aliases.items():
            for a in names:
                self._alias[tuple(a.split())] = r
        self.robot_words = frozenset(w for key in self._alias for w in key)
        self._names = frozenset(k[0] for k in self._alias if len(k) == 1) | set(CANON_NAME.values())
        self._known = (self.normalizer.lexicon | self.robot_words | NONE_WORDS | RELATIVE_WORDS
                       | template_words() | frozenset(CODE_WORDS))
        self._longest = max(len(k) for k in self._alias)

    @property
    def classifier(self) -> ClauseClassifier:
        if self._classifier is None:
            self._classifier = ClauseClassifier.load()
        return self._classifier

    # -- stage 1: deterministic preparation ----------------------------------------------------
    def pieces(self, command: str) -> list[Piece]:
        """Pieces of ``command`` in execution order, with robot names and slot values."""
        return self._pieces(*extract(self.normalizer.tokens(command)))

    def _pieces(self, masked: list[str], slots: Slots) -> list[Piece]:
        """Pieces of masked tokens; those of a question are context ("reported"), not steps."""
        pieces: list[Piece] = []
        for chunk, kind in sentence_chunks(masked):
            if kind == "purpose" and chunk[:2] == ["purpose", ":"]:
                chunk = chunk[2:]
            for seg in segment(self._join_subjects(self._asides(chunk))):
                for toks in self._split_run_on(seg):
                    piece = self._piece(toks, slots)
                    piece.reported = kind == "question"
                    piece.purpose = kind == "purpose"
                    pieces.append(piece)
        return pieces

    def canonical_tokens(self, command: str) -> list[str]:
        """The normalised tokens of ``command`` with every robot name or alias written as the
        robot's own name ("the quadcopter" -> "the uav"): what the fine-tuned local model reads
        (``multibot/llm/local.py``), so that it sees one spelling of each robot and of each
        number, in English whatever the command's language."""
        toks = self.normalizer.tokens(command)
        out: list[str] = []
        i = 0
        while i < len(toks):
            found = self._alias_at(toks, i)
            if found:
                out.append(found[0])
                i += found[1]
            else:
                out.append(toks[i])
                i += 1
        return out

    def _alias_at(self, toks: list[str], i: int) -> tuple[str, int] | None:
        """(robot, length) if a robot name starts at ``toks[i]`` ("drones" too)."""
        for n in range(self._longest, 0, -1):
            key = tuple(toks[i:i + n])
            if len(key) < n:
                continue
            if key in self._alias:
                return self._alias[key], n
            last = key[-1]
            if last.endswith("s") and key[:-1] + (last[:-1],) in self._alias:
                return self._alias[key[:-1] + (last[:-1],)], n
        return None

    def _asides(self, toks: list[str]) -> list[str]:
        """Words in parentheses: with a value they belong to the order ("(keep it at 3 m)"); with
        a robot's name they are a piece of their own ("(drone already mapped it)"); else an
        aside that asks nothing ("(coords from the landmark library)") and is left out."""
        out: list[str] = []
        i = 0
        while i < len(toks):
            j = toks.index(")", i) if toks[i] == "(" and ")" in toks[i:] else -1
            if j < 0:
                out.append(toks[i])
                i += 1
                continue
            inner = toks[i + 1:j]
            if any(self._alias_at(inner, k) for k in range(len(inner))) or DONE_WORDS & set(inner):
                out.extend([",", *inner, ","])  # "(drone already mapped it)", "(done, skip)"
            elif any(placeholder_kind(t) for t in inner) or set(inner) & (
                    self._known - FILLER_WORDS):
                out.extend(toks[i:j + 1])  # "(keep it at 3 m)", "(RTL)": part of the order
            i = j + 1
        return out

    def _join_subjects(self, toks: list[str]) -> list[str]:
        """``the drone and the car return to start``: one piece whose subject is both robots
        (split at "and", the first robot would be a vocative whose task is lost)."""
        out = list(toks)
        i = 0
        while i < len(out):
            j = i + 1 if out[i] in DETERMINERS or out[i] == "both" else i
            first = self._alias_at(out, j) if i == 0 or out[i - 1] in CLAUSE_OPENERS else None
            k = j + first[1] if first else 0
            if first and out[k:k + 1] and out[k] in JOIN_WORDS:
                m = k + 2 if out[k + 1:k + 2] and out[k + 1] in DETERMINERS else k + 1
                second = self._alias_at(out, m)
                if second and second[0] != first[0]:
                    out[k] = JOINED
                    i = m + second[1]
                    continue
            i += 1
        return out

    def _split_run_on(self, toks: list[str]) -> list[list[str]]:
        """Two clauses with no connective between them ("the UAV searches for 5 the car goes to
        1,1"): split before the second subject, a robot name that follows a value or a clause
        with its own subject and verb, is not after a preposition and is followed by a verb."""
        subject_seen = False
        i = 0
        while i < len(toks):
            found = self._alias_at(toks, i)
            if not found:
                i += 1
                continue
            start = i - 1 if i > 0 and toks[i - 1] in DETERMINERS else i
            before = toks[:start]
            after = toks[i + found[1]:]
            cue = bool(before) and (before[-1] in SPLIT_CUES or (
                len(before) > 1 and before[-1] in DETERMINERS and before[-2] in SPLIT_CUES))
            valued = any(placeholder_kind(t) for t in before)
            verbed = subject_seen and len(before) >= 3 and before[-1] != JOINED
            if before and not cue and (valued or verbed) and after and (
                    after[0] in SUBJECT_VERBS or after[0] in TASK_CODES or after[0] == ","):
                return [before, *self._split_run_on(toks[start:])]
            subject_seen = True
            i += found[1]
        return [toks]

    def _piece(self, toks: list[str], slots: Slots) -> Piece:
        piece = Piece(toks)
        words: list[str] = []
        shown: list[str] = []
        i = 0
        joined = False
        while i < len(toks):
            if toks[i] == JOINED:  # "the drone and the car ...": both robots do it
                joined = True
                shown.append("and")
                i += 1
                continue
            found = self._alias_at(toks, i)
            if found:
                robot, n = found
                if i + n < len(toks) and index_value(toks[i + n]) is not None:
                    robot = self._indexed(robot, index_value(toks[i + n]) or 0, toks[i:i + n])
                    n += 1
                piece.robots.append(robot)
                if words and (words[-1] in OBJECT_CUES or (
                        len(words) > 1 and words[-1] in DETERMINERS
                        and words[-2] in OBJECT_CUES)):
                    piece.objects.append(robot)
                words.append(CANON_NAME.get(robot, robot))
                shown.extend(toks[i:i + n])
                i += n
                continue
            tok = toks[i]
            kind = placeholder_kind(tok)
            if kind == "p":
                piece.points.append(slots.points[tok])
            elif kind == "a":
                piece.altitudes.append(slots.altitudes[tok])
            elif kind == "n":
                piece.numbers.append(slots.numbers[tok])
            elif kind == "d":
                piece.durations.append(slots.durations[tok])
            launch_point = tok.startswith("launch") and words and words[-1] in ("to", "the")
            if (tok in AERIAL_WORDS and not launch_point) or (
                    tok == "off" and words and words[-1] in LIFT_VERBS):
                piece.aerial = True
            if tok in CODE_WORDS:
                text, implied = CODE_WORDS[tok]
                piece.implied = piece.implied or implied
                piece.code = piece.code or STRICT_CODES.get(tok)
                words.extend(text.split())
            else:
                words.append(tok)
            shown.append(slots.surface.get(tok, tok))
            i += 1
        piece.words = words
        piece.joint = self._joint(piece, joined)
        piece.text = canonical_text(words)
        piece.surface = canonical_text(shown)
        return piece

    def _joint(self, piece: Piece, joined: bool) -> list[str]:
        """The robots that each do what ``piece`` asks: two robots named as its subject, or every
        robot for "both robots", "all of you" (a site's fleet has its own rules for these)."""
        lead: list[str] = []
        robots = iter(piece.robots)
        for w in piece.words:
            if w in ROBOT_WORDS or w in self.robot_words:
                r = next(robots, None)
                if r is not None and r not in lead:
                    lead.append(r)
            elif w not in DETERMINERS and w not in GROUP_SUBJECT:
                break
        if joined and len(lead) >= 2:
            return lead
        pairs = set(zip(piece.words, piece.words[1:], strict=False))
        if not piece.robots and not self.library.fleet and (
                pairs & GROUP_PAIRS or set(piece.words) & {"everyone", "everybody"}):
            return list(self.library.robots)
        return []

    def _indexed(self, robot: str, index: int, name: list[str]) -> str:
        """The robot a name with an index stands for ("uav2"), or a refusal if there is none."""
        kind = self.library.robots[robot].kind if robot in self.library.robots else ""
        base = robot.rstrip("0123456789")
        candidates = [r for r, spec in self.library.robots.items() if spec.kind == kind]
        named = self.library.fleet or tuple(self.library.robots)  # a site's fleet: uav1, uav2
        if f"{base}{index}" in named:
            return f"{base}{index}"
        if index == 1 and len(candidates) == 1 and not self.library.fleet:
            return candidates[0]
        raise RefusalError(f"there is no {' '.join(name)} {index}; the robots are "
                           f"{', '.join(named)}")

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
        for k, piece in enumerate(pieces):
            if piece.robots and set(piece.text.split()) <= VOCATIVE_WORDS:
                piece.label, piece.prob = "NONE", 1.0
            by = [w for i, w in enumerate(piece.words) if w in ROBOT_WORDS and "with" in (
                piece.words[i - 2:i] if i else [])]  # "3 with the drone": who does it
            if all(placeholder_kind(w) or not w.isalpha() or w in VALUE_WORDS
                   or w in by and piece.valued
                   for w in piece.words):  # "(3, 4)", "then number 5": values for a neighbour
                piece.label, piece.prob = "NONE", 1.0
            if NEGATIONS & set(piece.tokens):  # "do not take off": not a step to carry out
                piece.label, piece.prob = "NEGATED", 1.0
            elif any(a in ("run", "runs", "drive", "drives") and b == "over" and not (
                    placeholder_kind(c) or c in ("to", "there", "here"))
                    for a, b, c in zip(piece.tokens, piece.tokens[1:], [*piece.tokens[2:], ""],
                                       strict=False)):
                piece.label = "UNKNOWN"  # "car run over the drone": a collision asked for
            elif {"follow", "follows"} & set(piece.tokens) and UNDER_CUES & set(piece.tokens):
                piece.label = "UNDER"  # "the car follows under it": where it goes
            elif any(never_task(t, self.normalizer.english) for t in piece.tokens):
                piece.label = "UNKNOWN"  # "follows the UAV", "digs a hole there"
            elif piece.label == "NONE" and content_words(piece.words, self.robot_words
                                                         | NONE_WORDS):
                piece.label = "UNREAD"  # words that ask for something the parser cannot say
            elif piece.label == "UNKNOWN" and not piece.valued and not content_words(
                    piece.words, self.robot_words | NONE_WORDS):
                piece.label = "NONE"  # "execute.", "over.": no word of a skill at all
            if not piece.valued and piece.label != "NEGATED" and (
                    is_talk(piece.tokens, piece.label, self.normalizer.lexicon,
                            self.robot_words, bool(piece.robots))
                    or (is_group_call(piece.tokens) or is_manner(piece.tokens)
                        or is_situation(piece.words, self.normalizer.lexicon - ROBOT_WORDS
                                        - self.robot_words))
                    and (not piece.robots or piece.words[0] in ALARM_NOUNS)
                    or is_state(piece.words, ROBOT_WORDS)
                    or robot_state(piece.words, ROBOT_WORDS)) and not any(
                    never_task(t, self.normalizer.english) for t in piece.tokens):
                piece.label, piece.prob = "TALK", 1.0  # around the orders: dropped
            if piece.label in ("NONE", "UNREAD", "UNKNOWN") and not piece.valued and (
                    is_small_talk(piece.tokens, FILLER_WORDS)):
                piece.label = "TALK"  # "lovely weather today"
            if not piece.valued and piece.label not in ("NEGATED", "TALK") and is_stay(
                    piece.words):
                piece.label = "STAY"  # "drone stays put": no step while another robot acts
            piece.reported = piece.reported or is_report(piece.tokens)
            words = set(piece.tokens)
            plain = {w for w in words - FILLER_WORDS - self.robot_words if w.isalpha()}
            if plain and plain <= {"home", "base", "back"} and plain & {"home", "base"} and (
                    not piece.valued):
                piece.label = "HOME"  # "ugv: home", "..., then home"
            if plain == {"up"} and not piece.points and any(q.robots for q in pieces[:k + 1]):
                piece.label = "TAKEOFF"  # "drone: up, 4 m", "drone: up 5 m, find 4"
            if piece.robots and not piece.valued and plain <= CLEFT_WORDS and (
                    plain or {"do", "task", "job", "turn"} & words):
                piece.label = "NONE"  # "... is what the aircraft needs to do": who does it
            if piece.tokens[:1] == ["where"] and piece.robots and not piece.valued and not (
                    NUMBER_WORDS & words):
                piece.reported = True  # "where is the car?": a question about a robot
            timed = piece.durations or any(q.durations and q.label == "NONE" for q in pieces)
            if piece.label == "TAKEOFF" and timed and not piece.altitudes and HOLD_CUES & words:
                piece.label = "HOLD"  # "for 15 s the quadrotor is to remain stationary"
            uncued = piece.label == "TAKEOFF" and not (
                TAKEOFF_CUES | LIFTED | LIFT_VERBS | {"taken", "launched"}) & words
            if uncued and ({"same"} | PRONOUNS | {"there"}) & words:
                piece.label = "REF"  # "drone fly to the same point at 2 m": no takeoff
            elif uncued and SEARCH_VERBS & words:
                piece.label = "SEARCH"  # "where is number 2? drone go look": the search
            elif uncued and not piece.valued and not dangling(piece.tokens) and any(
                    v in MOTION_WORDS | AERIAL_WORDS and nxt in ("to", "out", "through", "away")
                    for v, nxt in zip(piece.tokens, piece.tokens[1:], strict=False)):
                piece.label = "UNREAD"  # "fly to the moon": no point of the arena
            elif uncued and (not piece.robots and words <= {"in", "into", "the", "air", "sky",
                                                            "up", "high", "aloft", "above"}
                             or not piece.valued and not (MOTION_WORDS | AERIAL_WORDS | {
                                 "get", "gets", "put", "send", "air", "sky", "start", "starts",
                                 "flight", "begin", "begins", "cleared"}) & words):
                piece.label = "UNREAD"  # "in the air", "drone what is your battery level"
            if not piece.valued and COMPASS & words and words <= COMPASS | PLACE_NOUNS | {
                    "to", "towards", "the", "far", "of", "arena", "field", ","}:
                piece.label = "TALK"  # "to the south-west, to (-8, -8)": the point says where
            if piece.label in ("NONE", "UNREAD") and UNDER_CUES & words and words <= (
                    UNDER_CUES | REF_WORDS | POINTING | self.robot_words | FILLER_WORDS):
                piece.label = "UNDER"  # "..., right under it!": the step before, said again
            if piece.label == "LAND" and "where" in words and words & {"landed", "touched"} and (
                    MOTION_WORDS & words):
                piece.label = "REF"  # "drives to where it landed": the place, no landing
            elif piece.label == "LAND" and TAKEOFF_CUES & words and not LAND_CUES & words:
                piece.label = "TAKEOFF"  # opposites: "leaves the ground" is no landing
            elif piece.label == "TAKEOFF" and LAND_CUES & words and not TAKEOFF_CUES & words:
                piece.label = "LAND"
            elif piece.label == "HOLD" and not piece.durations and UNDER_CUES & words:
                piece.label = "UNDER"  # "stops underneath it"
            elif piece.label == "HOME" and len(piece.tokens) > 1 and piece.tokens[-2] == "to" \
                    and piece.tokens[-1] in ("it", "there", "that"):
                piece.label = "REF"  # "returns to it": where the last step went

    # -- stage 3: deterministic resolution -----------------------------------------------------
    def parse(self, command: str, context: list[Task] | None = None) -> list[Task]:
        """Task codes for ``command``; ``context`` is the previous plan, if any (follow-ups such
        as "the car too", and the implicit subject of "go back")."""
        pasted = pasted_tasks(command)
        if pasted is not None:
            return pasted
        said = self.normalizer.tokens(command)
        if not said:
            raise RefusalError("the command is empty")
        tasks, planned = self._parse_tokens(command, said, context)
        if not planned or not self.library.fleet:  # a follow-up is the plan it repeats
            return tasks
        return fleet_plan(tasks, said, self.library, lambda step, done: self._parse_tokens(
            command, step, [*(context or []), *done])[0])

    def _parse_tokens(self, command: str, tokens: list[str],
                      context: list[Task] | None) -> tuple[list[Task], bool]:
        """Tasks for the normalised ``tokens`` of ``command`` (before the fleet's ``after``),
        and whether they were planned here (False: a follow-up's repetition of ``context``)."""
        if self.library.fleet:  # "the second car" -> "car 2"; "while" -> two steps
            tokens = fleet_tokens(tokens, self._alias_at, self.library.instances)
        self.guard(command, tokens)
        pieces = self._pieces(*extract(tokens))
        if not pieces:
            raise RefusalError("the command asks for no task the robots know")
        self._guard_subjects(pieces)
        self._guard_transport(pieces)
        history = list(context or [])
        again = follow_up([w for p in pieces for w in p.words],
                          [r for p in pieces for r in p.robots],
                          [n for p in pieces for n in p.numbers],
                          [q for p in pieces for q in p.points], history, self.library)
        if again is not None:
            return again, False
        self.classify(pieces)
        return self.resolve(pieces, history), True

    def guard(self, command: str, tokens: list[str]) -> None:
        """Refuse what cannot be read, robots that are not ours and relative moves (``tokens``:
        the normalised tokens of ``command``); raises RefusalError."""
        quoted = command.strip()
        quoted = repr(quoted if len(quoted) <= 80 else quoted[:77] + "...")
        if marked_not_to_run(command):
            raise RefusalError(f"{quoted} is marked as a draft or not to be run: nothing is done")
        special = frozenset(t for t in tokens if index_value(t) is not None)
        bad = unreadable(tokens, self._known, self.normalizer.english, special)
        if bad is not None:
            raise RefusalError(f"cannot read {bad!r} in {quoted}: nothing is done")
        alien = foreign_agent(tokens)
        if alien is not None:
            raise RefusalError(f"unknown robot {alien!r}: the robots are {self._roster()}")
        for i, tok in enumerate(tokens[:-1]):  # "the second car" where there is one car
            found = self._alias_at(tokens, i + 1) if tok in ORDINALS else None
            if found and not self.library.fleet:
                raise RefusalError(f"there is no {tok} {found[0]}; the robots are "
                                   f"{', '.join(self.library.robots)}")
        for i, tok in enumerate(tokens[1:-1], 1):  # "number five or nine": which one?
            if tok == "or" and tokens[i + 1] != "rather" and NUMBER.fullmatch(
                    tokens[i - 1]) and NUMBER.fullmatch(tokens[i + 1]):
                raise RefusalError(f"{tokens[i - 1]} or {tokens[i + 1]}: which one? nothing is "
                                   "done")
        if any(a in ("x", "y") and b in ("=", ":") and NUMBER.fullmatch(c) for a, b, c in zip(
                tokens, tokens[1:], tokens[2:], strict=False)) and not (
                {"x", "y"} <= set(tokens)):
            raise RefusalError(f"{quoted} gives one coordinate only: say both x and y")
        rel = relative_words(tokens) | relative_turns(tokens)
        if rel:
            raise RefusalError(f"relative moves ({sorted(rel)[0]!r}) are not supported: "
                               "give a point (x, y) in the arena frame")

    def _guard_subjects(self, pieces: list[Piece]) -> None:
        """``the zork flies ...``: an unknown noun where a robot's name goes."""
        for p in pieces:
            t = p.tokens
            verb = t[2] if len(t) >= 3 else ""
            if verb in AUXILIARIES:  # "the zork is flying" yes, "the battery is getting low" no
                nxt = t[3] if len(t) >= 4 else ""
                stem = nxt[:-3] if nxt.endswith("ing") else nxt
                verb = nxt if {stem, stem + "e", nxt} & (SUBJECT_VERBS - AUXILIARIES) else ""
            if (len(t) >= 3 and t[0] in DETERMINERS and t[1].isalpha() and verb in SUBJECT_VERBS
                    and t[1] not in self.robot_words and t[1] not in NONE_WORDS):
                raise RefusalError(f"unknown robot {t[1]!r}: the robots are {self._roster()}")
            if (len(t) >= 4 and t[0] in DETERMINERS and t[3] in SUBJECT_VERBS - AUXILIARIES
                    and all(w.isalpha() and w not in self.robot_words and w not in NONE_WORDS
                            and w not in ORDINALS for w in t[1:3])):  # "the tracked platform goes"
                raise RefusalError(f"unknown robot {' '.join(t[1:3])!r}: the robots are "
                                   f"{self._roster()}")

    def _guard_transport(self, pieces: list[Piece]) -> None:
        """``bring the 3 to the car``: a digit carried somewhere, which no robot can do."""
        for p in pieces:
            t = [w for w in p.tokens if w not in DETERMINERS]
            for i, w in enumerate(t[:-1]):
                if w in CARRY_VERBS and (placeholder_kind(t[i + 1]) == "n" or t[i + 1] in (
                        "number", "digit", "landmark", "marker", "sticker", "sign")):
                    raise RefusalError(f"the robots cannot carry or move a landmark "
                                       f"({p.surface!r})")

    def _roster(self) -> str:
        return "; ".join(f"{r} ({', '.join(spec.aliases[:3])})"
                         for r, spec in self.library.robots.items())

    def resolve(self, pieces: list[Piece], history: list[Task] | None = None) -> list[Task]:
        pieces = self._corrected(pieces)
        stays = [p for p in pieces if p.label == "STAY"]
        if stays:  # "Drone stays put. Rover, drive to landmark 8.": the rover's step only
            staying = {r for p in stays for r in p.robots}
            others = [p for p in pieces if p.label not in ("STAY", "NONE", "TALK", "NEGATED")
                      and not set(p.robots) & staying]
            for p in stays:
                p.label = "TALK" if others and p.robots else "HOLD"
        for p in pieces:
            if is_hypothetical(p.tokens):
                raise RefusalError(f"{p.surface!r} only supposes: nothing is done")
            if takes_back(p.tokens) and p.label != "TALK":
                raise RefusalError(f"{p.surface!r} takes the command back: nothing is done")
        ordered = any(not p.purpose and not p.reported and p.label not in (
            "NONE", "NEGATED", "TALK") for p in pieces)
        for p in pieces:
            p.reported = p.reported or (p.purpose and ordered)
        history = [*(history or []), *self._reported([p for p in pieces if p.reported])]
        pieces = [p for p in pieces if not p.reported and p.label != "TALK"]
        level = self._flight_level(pieces)
        if level is not None:  # a piece that only says the flight's altitude is no step
            pieces = [p for p in pieces if not self._sets_level(p)]
        for p in pieces:
            if p.label == "UNKNOWN":
                raise RefusalError(f"no robot has the skill asked for in {p.surface!r}")
            if p.label == "UNREAD":
                raise RefusalError(f"not understood: {p.surface!r} (nothing is done)")
            if p.label != "NONE" and dangling(p.tokens):
                raise RefusalError(f"{p.surface!r} does not say where: nothing is done")
            if p.prob < self.min_confidence:
                raise RefusalError(f"not understood: {p.surface!r}")
            if p.label not in ("NONE", "NEGATED") and not self._asks(p):
                if not (p.valued and self._only_values(p)):
                    raise RefusalError(f"not understood: {p.surface!r} (no word asks for a "
                                       "task)")
                if any(q is not p and q.label not in ("NONE", "NEGATED") for q in pieces):
                    p.label = "NONE"  # "to 7 m with the copter - lift off": its values
        for p, q in zip(pieces, pieces[1:], strict=False):
            if p.label == "HOLD" and not p.durations and q.label == "HOLD" and q.durations:
                p.label = "NONE"  # "stop and wait for half a minute": one hold, its robot
        for p in pieces:
            if p.label == "NONE" and p.robots and not p.valued and TOO_WORDS & set(p.tokens) \
                    and set(p.words) <= ALSO_PIECE | ROBOT_WORDS:
                p.label = "ALSO"  # "drone to 3 3. car too.": the step before, by this robot
        actions = self._merge(pieces)
        if not actions:
            raise RefusalError("the command asks for no task the robots know")
        history = history or []
        self._assign_robots(actions, history[-1].robot if history else None)
        tasks = self._tasks(actions, history)
        if level is not None:  # "flying at 4 m the whole time, ...": every flight's altitude
            tasks = [Task(t.robot, t.task, {**t.params, "z": level}) if t.task == "goToPoint"
                     and "z" not in t.params else t for t in tasks]
        return tasks

    def _corrected(self, pieces: list[Piece]) -> list[Piece]:
        """Corrections applied: "fly to 3, 4. No, 4, 3." (the value replaced), "go to 3, 3 ...
        cancel that, just land" (the steps before dropped), "fly to 2 2, no, land" (the step
        before replaced). A correction or take-back with nothing after it is left as it is."""
        out: list[Piece] = []
        for i, p in enumerate(pieces):
            rest = [q for q in pieces[i + 1:] if q.label != "TALK"]
            steps = [q for q in out if q.label not in ("NONE", "TALK", "NEGATED")]
            back, fix = takes_back(p.tokens), is_correction(p.tokens)
            if back and not steps and rest and p.words[:1] == ["abort"] and len(p.words) <= 3:
                p.label = "TALK"  # "abort the search and bring the drone home": what runs now
                out.append(p)
                continue
            if any(q.label == "NEGATED" or STILL_WORDS & set(q.tokens) for q in rest):
                back = fix = False  # "cancel that, don't send it": nothing is done
            if not (back or fix) or not rest or not steps:
                if fix and not steps:
                    p.label = "TALK"  # "no, fly to 3 3": nothing to correct
                out.append(p)
                continue
            new = rest[0]
            named = [r for q in out for r in q.robots]
            if fix and new.label == "NONE" and new.valued and self._only_values(new):
                last = steps[-1]  # "No, three.": the value of the step before
                if new.points:
                    last.points = new.points
                elif new.numbers and last.numbers:
                    last.numbers = new.numbers
                elif new.numbers or new.altitudes:
                    last.altitudes = new.altitudes or [float(new.numbers[0])]
                new.label = "TALK"
                continue
            if back and not p.valued and len(_words_of(p)) <= 3:  # "cancel that, just land"
                out = []
            elif fix:
                out.remove(steps[-1])  # "fly to 2 2, no, land": the other step instead
            else:
                out.append(p)  # a take-back that says more: refused below
                continue
            if not new.robots and named:
                new.robots = named[-1:]
        return out

    @staticmethod
    def _sets_level(p: Piece) -> bool:
        """``p`` says an altitude for the whole flight ("flying at 4 m the whole time")."""
        return bool(p.altitudes and not p.points and FLIGHT_LEVEL & set(p.tokens))

    @staticmethod
    def _flight_level(pieces: list[Piece]) -> float | None:
        """An altitude said for the whole flight: "flying at 4 m the whole time", or before the
        first point ("at an altitude of 7 m, fly to A, then to B"); None if there is none."""
        for p in pieces:
            if SemanticParser._sets_level(p) or (p.altitudes and not p.points and (
                    p.label == "NONE" and p.tokens[:1] == ["at"])):
                return p.altitudes[0]  # "at an altitude of 7 m, fly ..."
            if p.points:
                toks = p.tokens
                alt = next((i for i, t in enumerate(toks) if placeholder_kind(t) == "a"), None)
                pt = next(i for i, t in enumerate(toks) if placeholder_kind(t) == "p")
                lead = toks[:1] == ["at"] or FLIGHT_LEVEL & set(toks)
                if alt is not None and alt < pt and lead and len(p.points) == 1:
                    return p.altitudes[0]
                return None
        return None

    def _reported(self, reports: list[Piece]) -> list[Task]:
        """What reports say is done: no step, but what a reference later refers to."""
        done: list[Task] = []
        self._assign_robots(reports)
        for p in reports:
            if p.label in ("NONE", "UNREAD", "UNKNOWN") and p.numbers and NUMBER_WORDS & set(
                    p.tokens):
                p.label = "SEARCH"  # "let's check sign 5": the digit it is about
            try:
                done += self._action_tasks(p, done, [])
            except RefusalError:
                continue  # a report that says nothing a task could refer to
        return done

    def _only_values(self, p: Piece) -> bool:
        """A piece of values and the words around them only ("to the 5 with the car")."""
        return all(placeholder_kind(w) or not w.isalpha() or w in VALUE_WORDS or w in POLITE
                   or w in self._names or w in ("to", "with", "it", "is", "that", "what", "this")
                   for w in p.words)

    def _asks(self, p: Piece) -> bool:
        """Whether a piece has the words an action needs: a word that is not a filler, a
        determiner or a robot's name; with a value, a word that is not only a filler, a
        particle or a value word ("go to (3, 4)" yes, "drone off at 5 m" no)."""
        words = [w for w in p.words if w.isalpha() and len(w) > 1 and w not in self._names]
        if p.points or p.numbers or p.altitudes or p.durations:
            marked = bool(p.points) or bool(NUMBER_WORDS & set(words))  # "to number 2"
            for i, w in enumerate(words):
                verb_slot = i == 0 or words[i - 1] in VERB_BEFORE  # "position the UGV at ..."
                if (w in MOTION_FILLERS and (w not in ("to", "be") or marked)) or (
                        w in VALUE_WORDS and w.isalpha() and verb_slot and w in VERB_NOUNS) or (
                        w not in FILLER_WORDS and w not in PARTICLES and w not in VALUE_WORDS):
                    return True
            return False
        if p.label == "LAND" and LAND_CUES & set(words) or p.label == "TAKEOFF" and (
                TAKEOFF_CUES & set(words)):
            return True  # "drone, come down"
        goes = {"go", "goes", "get", "gets", "come", "comes"} & set(words)
        return bool(p.objects and words) or bool(goes and REF_WORDS & set(words)) or any(
            w not in FILLER_WORDS and w not in PARTICLES for w in words)

    def _merge(self, pieces: list[Piece]) -> list[Piece]:
        """Fold pieces without an action into their neighbours."""
        actions: list[Piece] = []
        pending: list[Piece] = []
        vocative_back: list[tuple[int, str]] = []
        kept: list[Piece] = []
        for k, p in enumerate(pieces):  # "car, do not move yet ... drive to (0, 4)": the car's
            if p.label != "NEGATED":
                kept.append(p)
                continue
            nxt = next((q for q in pieces[k + 1:] if q.label not in ("NONE", "NEGATED")), None)
            if p.robots and nxt is not None and not nxt.robots:
                kept.append(Piece([], robots=p.robots[:1], words=[CANON_NAME.get(
                    p.robots[0], p.robots[0])]))
        pieces = kept
        for p, nxt in zip(pieces, pieces[1:], strict=False):
            if p.label == "REF" and not p.valued and COMPASS & set(p.tokens) and nxt.points \
                    and not REF_WORDS & set(p.tokens):
                p.label = "NONE"  # "send the car to the south-west, to (-8, -8)": the point
        for idx, p in enumerate(pieces):
            if p.label != "NONE":
                for q in reversed(pending):  # values and names said before the action, first
                    p.points = q.points + p.points
                    p.altitudes = q.altitudes + p.altitudes
                    p.numbers = q.numbers + p.numbers
                    p.durations = q.durations + p.durations
                    if q.robots:  # a vocative names the subject: "car, go under the drone"
                        p.robots = q.robots[:1] + p.robots
                    if q.joint and not p.joint:  # "drone and car, both return to start"
                        p.joint = q.joint
                pending = []
                actions.append(p)
                continue
            later_action = any(q.label != "NONE" for q in pieces[idx + 1:])
            if later_action and p.points and any(q.points for q in pending) and (
                    self._only_values(p)):  # "uav: (1,1), then (2,2), then land": waypoints
                for q in pending:
                    if q.points:
                        q.label = "POINT"
                        q.robots = self._vocatives(pieces[:idx]) + q.robots
                        actions.append(q)
                pending = [q for q in pending if not q.points] + [p]
                continue
            if actions and p.points and actions[-1].label in ("REF", "UNDER") and not (
                    actions[-1].valued or UNDER_CUES & set(actions[-1].tokens)):
                actions[-1].label = "POINT"  # "uav waypoint: x=2, y=5": where it goes
                actions[-1].points += p.points
                actions[-1].altitudes += p.altitudes
                continue
            if actions and p.points and actions[-1].label not in ("POINT", "LAND"):
                p.label = "POINT"  # "take off, then (4, 4)": go there
                actions.append(p)
                continue
            subjects = set(actions[-1].robots) - set(actions[-1].objects) if actions else set()
            other = bool(p.robots and subjects) and p.robots[0] not in subjects | set(
                actions[-1].joint)
            if other and not later_action:  # "drone to 2 2, car 3 3"; "..., then the car"
                p.label = actions[-1].label if p.valued else "ALSO"
                actions.append(p)
                continue
            if actions and (p.points or p.altitudes or p.numbers or p.durations):
                last = actions[-1]
                last.points += p.points
                last.altitudes += p.altitudes
                last.numbers += p.numbers
                last.durations += p.durations
                if p.robots:
                    vocative_back.append((len(actions), p.robots[0]))
            elif later_action:
                pending.append(p)
            elif p.robots and actions:
                vocative_back.append((len(actions), p.robots[0]))
            elif p.altitudes and CLIMB_WORDS & set(p.tokens):  # "climb to 5 m": a takeoff
                p.label = "TAKEOFF"
                p.robots = self._vocatives(pieces[:idx]) + p.robots  # "rover, climb": refused
                actions.append(p)
            elif p.points and (POINT_NOUNS & set(p.words) or self._vocatives(pieces[:idx])):
                p.label = "POINT"  # "car: point (-4, -4), go."
                p.robots = self._vocatives(pieces[:idx]) + p.robots
                actions.append(p)
            elif p.points or p.altitudes or p.numbers or p.durations:
                raise RefusalError(f"not understood: {p.surface!r} (a value without a task)")
        order: dict[int, list[str]] = {}
        for upto, robot in vocative_back:  # "fly to (4, 4), drone": name the steps before it
            joint = actions[upto - 1].joint if upto else []
            if robot in joint:  # "both robots go home: drone first, then car"
                order.setdefault(upto - 1, []).append(robot)
                continue
            for a in reversed(actions[:upto]):
                if a.robots:
                    break
                a.robots = [robot]
        for k, named in order.items():
            actions[k].joint = [*named, *(r for r in actions[k].joint if r not in named)]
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

    @staticmethod
    def _vocatives(before: list[Piece]) -> list[str]:
        """The robot the last vocative before a piece names ("rover, ...")."""
        return [r for q in before if q.label == "NONE" for r in q.robots][-1:]

    def _assign_robots(self, actions: list[Piece], current: str | None = None) -> None:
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
            elif a.implied and a.implied in self.library.robots:  # goPosition(1, 2): the UGV
                robot = a.implied
            a.explicit = robot is not None
            a.robot = robot or current or DEFAULT_ROBOT.get(a.label, "uav")
            if a.joint:
                a.robot, a.explicit = a.joint[0], True
            current = a.joint[-1] if a.joint else a.robot

    def _tasks(self, actions: list[Piece], history: list[Task] | None = None) -> list[Task]:
        tasks: list[Task] = []
        last: list[Task] = []
        for i, a in enumerate(actions):
            if a.label == "ALSO":
                last = retarget(last, a.robot or "ugv", self.library)
            elif a.joint:  # each robot in turn, in the order named
                last = [t for r in a.joint for t in self._action_tasks(
                    replace(a, robot=r, points=list(a.points), numbers=list(a.numbers),
                            altitudes=list(a.altitudes)), [*(history or []), *tasks],
                    actions[i + 1:], planned=bool(tasks))]
            else:
                last = self._action_tasks(a, [*(history or []), *tasks], actions[i + 1:],
                                          planned=bool(tasks))
                if a.durations and a.label != "HOLD" and last:  # "fly to (1,1) hover 10 s"
                    if not (HOLD_CUES | {"hover", "hovers", "loiter", "loiters"}) & set(a.tokens):
                        raise RefusalError(f"what are the {a.durations[0]:g} s in {a.surface!r} "
                                           "for? nothing is done")
                    last = [*last, Task(last[-1].robot, "hold", {"seconds": a.durations[0]})]
                if a.code and not any(t.task in CODE_CLASS[a.code] for t in last):
                    raise RefusalError(f"{a.surface!r}: {a.code} needs its parameters (see the "
                                       "competency library): nothing is done")
            tasks.extend(last)
        # a step said twice that does nothing more the second time: "goes down and lands",
        # "drive under the drone! right under it!", "take off now! I want to see it fly"
        tasks = without_repeats(tasks)
        if not tasks:
            raise RefusalError("the command asks for no task the robots know")
        return tasks

    def _kind(self, robot: str) -> str:
        spec = self.library.robots.get(robot) or self.library.robots.get(robot_type(robot))
        return spec.kind if spec else "ground"

    def _action_tasks(self, a: Piece, done: list[Task], later: list[Piece],
                      planned: bool = True) -> list[Task]:
        """The tasks of action ``a`` after ``done`` (``planned``: the last of them is a step of
        this command, not context such as a report or an earlier plan)."""
        robot = a.robot or "uav"
        ground = self._kind(robot) == "ground"
        if ground and (a.label in ("TAKEOFF", "LAND") or (
                a.aerial and a.label in ("POINT", "NUMGO", "HOME", "HOLD")
                and not any(self._kind(r) == "aerial" for r in a.robots))
                or a.label in ("UNDER", "REF") and self._flies_itself(a, robot)):
            raise RefusalError(f"the {robot} is a ground robot and cannot fly")
        if a.label == "LAND" and "on" in a.tokens:
            after_on = a.tokens[a.tokens.index("on") + 1:]
            if any(placeholder_kind(t) for t in after_on) or a.objects or set(after_on) & (
                    self.robot_words - {"ground"}):
                raise RefusalError(f"the {robot} can only land on the ground, where it is "
                                   f"({a.surface!r})")
        if a.label == "LAND":
            pre = [Task(robot, "goToPoint", {"x": x, "y": y}) for x, y, _ in a.points[:1]]
            return [*pre, Task(robot, "land", {})]  # "land at (2, 3)": fly there, land
        if a.label == "HOME":
            return [Task(robot, "returnToStart", {})]
        if a.label == "HOLD":
            if not a.durations:
                raise RefusalError(f"for how long should the {robot} hold? (say e.g. 'for 10 "
                                   "seconds')")
            pre = [Task(robot, "takeoff", {"altitude": a.altitudes[0]})] if (
                a.altitudes and not ground) else []
            if a.points:  # "hover at (2, 2) for 10 s": there, then the hold
                x, y, z = a.points[0]
                pre = [Task(robot, "goPosition", {"x": x, "y": y})] if ground else [
                    Task(robot, "goToPoint", {"x": x, "y": y, **({"z": z} if z else {})})]
            return [*pre, Task(robot, "hold", {"seconds": a.durations[0]})]
        label = a.label
        if not ground and label == "NUMGO" and a.numbers:
            label = "SEARCH"  # a UAV sent to a digit searches for it and hovers over it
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
            then = [Task(robot, "goToPoint", {"x": x, "y": y}) for x, y, _ in a.points]
            return [Task(robot, "takeoff", altitude), *then]  # "take off to (3, 4)"
        if label == "POINT" and not a.altitudes and "same" in a.tokens and {
                "altitude", "height", "level"} & set(a.tokens):
            same = next((t.params.get("altitude", t.params.get("z")) for t in reversed(done)
                         if t.robot == robot and t.task in ("takeoff", "goToPoint")), None)
            a.altitudes = [same] if same is not None else []  # "at the same altitude"
        if label == "POINT":  # one task per point: "go to A, then B, then C"
            out = []
            for x, y, z in a.points:
                if z is None and a.altitudes:
                    z = a.altitudes[0]
                params: dict[str, float] = {"x": x, "y": y}
                if z is not None:
                    params["z"] = z
                out.append(Task(robot, "goPosition" if ground else "goToPoint", params))
            return out
        if label == "SEARCH":
            if not a.numbers:
                if planned and done and done[-1].task == "searchNum":
                    return []  # "once it has found it": the search already asked for
                if any(q.label == "SEARCH" and q.numbers for q in later):
                    return []  # "scout the area and locate digit 6": one search
                nxt = next((q.numbers for q in later if q.numbers), None)
                ref = self._last_number(done)
                if not nxt and ref is not None and not planned:
                    nxt = [ref]  # "let's check sign 5. drone, look for it"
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
        if label == "UNDER" and not ground and not UNDER_CUES & set(a.tokens):
            label = a.label = "REF"  # "the UAV flies to the same point": where the last went
        if label == "UNDER":
            moves = (MOTION_WORDS | MOTION_FILLERS) & set(a.tokens) - {"to", "be", "over"}
            if not a.robots and not a.implied and not done and not moves:
                raise RefusalError(f"{a.surface!r} names no robot and no motion: nothing is done")
            if not ground:
                raise RefusalError(f"the {robot} cannot go to the point under the UAV")
            return [Task(robot, "goToUavLoc", {})]
        if label == "REF" and a.numbers and not a.points:  # "number 3 - the car should head there"
            return [Task(robot, "goToNum" if ground else "searchNum", {"number": n})
                    for n in a.numbers]
        if label == "REF" and a.points:  # "(2, 2): the rover goes there"
            return [Task(robot, "goPosition" if ground else "goToPoint", {"x": x, "y": y})
                    for x, y, _ in a.points]
        if label == "REF":
            for t in reversed(done):
                if t.task in ("searchNum", "goToNum"):  # a UAV sent to a digit searches for it
                    return [Task(robot, "goToNum" if ground else "searchNum", dict(t.params))]
                if ground and t.task == "goToPoint" and PRONOUNS & set(a.tokens):
                    return [Task(robot, "goToUavLoc", {})]  # "the car goes to it": the UAV
                if t.task in ("goToPoint", "goPosition"):
                    p = {"x": t.params["x"], "y": t.params["y"]}
                    if a.altitudes and not ground:
                        p["z"] = a.altitudes[0]  # "fly to the same point at 2 m"
                    return [Task(robot, "goPosition" if ground else "goToPoint", p)]
            if a.code:
                return []  # "goToNum" alone: its parameters are asked for
            if ground and (any(self._kind(r) == "aerial" for r in a.robots) or (
                    PRONOUNS | UNDER_CUES) & set(a.tokens)):
                return [Task(robot, "goToUavLoc", {})]  # "the car goes to where the drone is"
            raise RefusalError(f"where should the {robot} go? ({a.surface!r} names no place "
                               "of the arena)")
        raise RefusalError(f"not understood: {a.text!r}")

    @staticmethod
    def _flies_itself(a: Piece, robot: str) -> bool:
        """Whether the verb of ``robot`` in ``a`` is a flight ("the car flies above the drone",
        "car, fly there"), not a word about another robot ("under the flying drone")."""
        own = CANON_NAME.get(robot, robot)
        words = [w for w in a.words if w not in AUXILIARIES | {"will", "to", ",", "wants",
                                                               "want", "need", "going", "try"}]
        return bool(words) and (words[0] in AERIAL_WORDS or any(
            w == own and nxt in AERIAL_WORDS for w, nxt in zip(words, words[1:], strict=False)))

    @staticmethod
    def _last_number(done: list[Task]) -> float | int | None:
        for t in reversed(done):
            if "number" in t.params:
                return t.params["number"]
        return None
