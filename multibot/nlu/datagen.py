"""Seeded template generator of commands with their task codes (training and dev data).

Clauses are drawn from phrase templates per action (the six tasks, references such as "go
there", pieces without an action, and capabilities the robots do not have), filled with robot
names from the competency library's aliases and values in several notations (brackets, ``x =``
labels, number words, negative signs, unicode minus, CJK punctuation), then joined into
multi-step commands with sequence words, and perturbed with typos. ``training_clauses`` gives
(piece text, label) pairs for the clause classifier; ``dev_records`` full commands for
``multibot bench nlu``. Everything is drawn from an explicit ``numpy.random.Generator``.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from multibot.domain.competency import CompetencyLibrary

T = TypeVar("T")

Rng = np.random.Generator

WORDS = ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
         "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
         "eighteen", "nineteen", "twenty"]

TAKEOFF = [
    "{r} takes off", "{r} take off", "{r} lifts off", "{r} launches", "{r} gets airborne",
    "{r} goes airborne", "{r} should take off", "{r} rises into the air", "{r} leaves the ground",
    "{r} starts flying", "{r} does a takeoff", "{r} takeoff", "{r} ascends", "{r} goes up",
    "take off", "lift off", "launch {r}", "take off {r}", "get {r} airborne", "get {r} in the air",
    "get {r} off the ground", "make {r} take off", "have {r} take off", "let {r} take off",
    "start the flight", "begin flying", "takeoff", "take-off", "{r}, up into the air",
    "I want {r} to take off", "could {r} take off", "can you take off {r}", "{r} lift-off",
    "get up in the air", "{r} get yourself into the air", "put {r} in the air",
    "{r} has taken off", "{r} has lifted off", "{r} is airborne", "{r} is in the air",
    "{r} took off", "taking off", "lifting off", "{r} is up in the air", "launch",
    "{r} becomes airborne", "{r} lifts up", "{r} heads up into the sky", "{r} climbs into the air",
    "{r} gets off the ground",
    "lift off now", "{r} up", "up you go", "fly up", "{r} get going and take off",
]
TAKEOFF_ALT = [
    "{r} takes off to {a}", "{r} takes off to an altitude of {a}", "take off to {a}",
    "{r} lifts off to a height of {a}", "take off at {a}", "{r} climbs to {a} after takeoff",
    "launch {r} to {a}", "{r} takes off up to {a}", "get {r} up to {a}",
    "{r} take off and rise to {a}", "{r} takeoff {a}", "lift off to {a} of altitude",
    "take off to a height of {a}", "{r} goes airborne at {a}", "{r} ascends to {a}",
    "get {r} airborne at {a}", "{r} rises to {a}",
]
POINT = [
    "{r} {go} to {p}", "{r} should {go0} to {p}", "{go0} to {p}", "{go0} {r} to {p}",
    "send {r} to {p}", "move {r} to {p}", "take {r} to {p}", "get {r} to {p}",
    "bring {r} over to {p}", "{r} to {p}", "I want {r} at {p}", "put {r} at {p}",
    "{r} {go} over to {p}", "{r} {go} towards {p}", "{r} reaches {p}", "reach {p}",
    "could {r} {go0} to {p}", "{r} needs to {go0} to {p}", "navigate {r} to {p}",
    "{r} heads for {p}", "{r} makes its way to {p}", "have {r} {go0} to {p}",
    "let {r} {go0} to {p}", "{r}, {go0} to {p}", "{r} {go} to {p} now",
    "position {r} at {p}", "i need {r} at {p}", "{r} arrives at {p}", "{r} relocates to {p}",
    "{r} repositions to {p}", "{r} visits {p}", "{r} goes over to the point {p}",
    "{r} should be at {p}", "{r} {go} for {p}", "{r} moving to {p}", "{r} go {p}",
]
GO_ANY = [("goes", "go"), ("moves", "move"), ("heads", "head"), ("travels", "travel"),
          ("navigates", "navigate"), ("proceeds", "proceed"), ("gets", "get"),
          ("returns", "return"), ("cruises", "cruise"), ("zooms", "zoom"), ("hurries", "hurry"),
          ("rushes", "rush"), ("comes", "come"), ("runs", "run"),
          ("makes its way", "make your way")]
GO_AIR = [("flies", "fly"), ("hovers", "hover"), ("flies straight", "fly straight")]
GO_GROUND = [("drives", "drive"), ("rolls", "roll"), ("rides", "ride")]
POINT_Z_SUFFIX = [" at {a}", " at an altitude of {a}", " at a height of {a}", ", altitude {a}",
                  " at {a} altitude", " at {a} high", " with altitude {a}"]
SEARCH = [
    "{r} searches for {n}", "{r} looks for {n}", "{r} finds {n}", "{r} locates {n}",
    "{r} seeks {n}", "{r} scans for {n}", "{r} hunts for {n}", "{r} spots {n}",
    "{r} tracks down {n}", "{r} finds out where {n} is", "{r} searches the arena for {n}",
    "{r} looks for where {n} is", "search for {n}", "look for {n}", "find {n}", "locate {n}",
    "find where {n} is", "where is {n}", "search {n}", "{r} search {n}",
    "{r} detects {n}", "{r} identifies {n}", "scan the area for {n}", "{r} goes looking for {n}",
    "{r} goes and finds {n}", "find {n} with {r}", "use {r} to find {n}",
    "{r} tries to find {n}", "{r} discovers {n}", "{r} has to locate {n}",
    "send {r} to search for {n}", "have {r} look for {n}", "{r} explores to find {n}",
    "{r} determines the position of {n}", "{r} searches for the location of {n}",
    "{r} pinpoints {n}", "{r} surveys the arena for {n}", "{r} checks where {n} is",
    "{r} looks around for {n}", "{r} scouts for {n}", "{r} tries to locate {n}",
    "{r} figures out where {n} is", "{r} works out the location of {n}",
    "{r} searches around for {n}", "{r} goes and finds {n}",
    "{r} has found {n}", "{r} found {n}", "{r} has located {n}", "searchnum {n}",
    "{r} searchnum {n}", "{r} searches for the digital signage landmark {n}",
    "{r} looks for the digital signage with {n}", "{r} searching for {n}", "{r} find {n}",
    "{r} look around for {n}", "{r} go find {n}", "{r} has a look for {n}",
]
SEARCH_IT = [  # subordinate clauses that refer to a search ("once it has found it")
    "{r} has found it", "{r} has located it", "{r} finds it", "{r} has spotted it",
    "{r} found it", "{r} has detected it", "{r} located it", "{r} has seen it",
    "it is found", "{r} is done searching", "{r} has found the number",
]
NUMGO = [
    "{r} {go} to {n}", "{r} {go} to the position of {n}", "{r} {go} to where {n} is",
    "{r} {go} to the location of {n}", "{r} reaches {n}", "{go0} to {n}", "{go0} {r} to {n}",
    "send {r} to {n}", "take {r} to {n}", "{r} heads for {n}", "{r} {go} over to {n}",
    "{r} {go} to the place of {n}", "move {r} to where {n} is", "{r} {go} next to {n}",
    "{r} should {go0} to {n}", "{r} {go} to the spot of {n}", "{r} to {n}",
    "{r} {go} to the position where {n} was found", "bring {r} to {n}",
    "{r} approaches {n}", "{r} {go} up to {n}", "{r} {go} toward {n}", "{r} makes its way to {n}",
    "{r} visits {n}", "{r} arrives at {n}", "{r} arrives at the digital signage landmark {n}",
    "{r} reaches the digital signage landmark {n}", "{r} {go} to the digital signage of {n}",
    "gotonum {n}", "{r} gotonum {n}", "{r} {go} where {n} is located", "{r} goes and visits {n}",
]
UNDER = [
    "{r} {go} under {u}", "{r} {go} below {u}", "{r} {go} beneath {u}",
    "{r} {go} underneath {u}", "{r} {go} to where {u} is", "{r} {go} to the position of {u}",
    "{r} {go} to {u}", "{r} reaches below {u}", "{r} reaches {u}",
    "{r} {go} to the spot under {u}", "{r} positions itself under {u}",
    "{r} {go} to the location of {u}", "{r} {go} to the point below {u}",
    "send {r} under {u}", "{go0} {r} below {u}", "{r} {go} to {u}'s position",
    "{r} {go} right under {u}", "bring {r} to {u}", "{r} {go} to the place under {u}",
    "{go0} under {u}", "{r} {go} to the point beneath {u}", "{r} catches up with {u}",
    "{r} {go} to where {u} is hovering", "{r} {go} to the position of {u} now",
    "{r} parks under {u}", "{r} waits below {u}", "{r} sits beneath {u}",
    "{r} stops underneath {u}", "{r} gets below {u}", "{r} moves itself under {u}",
    "{r} arrives below {u}", "{r} arrives under {u}", "gotouavloc", "{r} gotouavloc",
    "{r} {go} to the spot right below {u}", "{r} positions itself beneath {u}",
]
REF = [
    "{r} {go} there", "{r} {go} to it", "{r} {go} to that position", "{r} {go} over there",
    "{r} {go} to that spot", "{r} {go} there too", "{r} {go} to the same place",
    "{r} {go} to that location", "send {r} there", "{r} {go} to that landmark",
    "{r} {go} to that number", "{go0} there", "{r} {go} to it as well",
    "{r} {go} to the found number", "{r} {go} to its position", "{r} {go} to that place",
]
NONE = [
    "{r}", "hey {r}", "ok {r}", "okay", "please", "now", "thanks", "thank you", "first",
    "{r} please", "listen {r}", "then", "too", "as well", "right away", "quickly", "hello",
    "attention {r}", "you", "alright", "there", "once there", "go on", "go ahead",
    "at {a}", "hold {a}", "stay at {a}", "altitude {a}", "and keep {a}", "at a height of {a}",
    "climb to {a}", "keep an altitude of {a}", "{a} high", "hover at {a}", "rise to {a}",
    "the {d}", "number {d}", "{d}", "the number {d} too", "and the {d}", "digit {d}",
    "if you can", "when ready", "robots", "ok then", "good", "over", "over and out", "roger",
    "copy that", "do you copy", "this is the operator", "as soon as possible",
    "when you are ready", "for me", "right now",
]
UNKNOWN = [
    "{r} picks up the box", "{r} takes a photo", "{r} takes a picture of the arena",
    "{r} records a video", "{r} honks", "{r} opens the gate", "{r} charges its battery",
    "{r} sprays water", "{r} does a flip", "{r} dances", "{r} sings a song",
    "{r} rotates 90 degrees", "{r} spins around", "{r} follows {u}",
    "{r} drops the package", "{r} delivers the parcel", "{r} grabs the ball", "{r} lands on {v}",
    "{r} carries the box", "{r} pushes the crate", "{r} tows the trailer", "{r} parks",
    "{r} patrols the arena", "{r} circles around", "{r} orbits the tower", "{r} beeps",
    "{r} flashes its lights", "{r} measures the temperature", "{r} reads the QR code",
    "{r} plays music", "{r} tells a joke", "what is the weather like", "how are you",
    "what time is it", "{r} shuts down", "{r} turns left",
    "{r} reverses", "{r} counts the numbers", "{r} picks up {n}",
    "{r} takes a photo of {p}", "{r} drops the box at {p}", "{r} paints {n}",
    "{r} erases {n}", "{r} moves {n} to {p}", "{r} destroys {n}", "{r} cleans the floor",
    "{r} mows the lawn", "{r} scans the QR code", "{r} reports its battery level",
    "{r} lowers the gripper", "{r} shoots the target",
    "{r} attacks {v}", "{r} docks", "{r} opens its gripper", "{r} turns on the camera",
    "{r} loads the cargo", "{r} digs a hole", "{r} recharges", "{r} lifts the box",
    "{r} pick it up", "tell me a story", "{r} self-destructs", "{r} calls home",
    "{r} follows it", "{r} turns around",
    "{r} photographs {n}", "{r} films {n}", "{r} records {n}", "{r} marks {n}",
    "{r} covers {n}", "{r} lands on {n}", "{r} delivers {n} to {v}", "{r} brings {n} to {v}",
    "{r} carries {n} to {p}", "{r} repaints {n}", "{r} lifts {n}", "{r} flips {n} over",
]


LAND = [
    "{r} lands", "{r} land", "land", "land {r}", "{r} lands now", "{r} touches down",
    "touch down", "{r} comes down and lands", "bring {r} down", "put {r} down on the ground",
    "{r} goes down and lands", "{r} descends and lands", "{r} lands where it is",
    "{r} lands in place", "{r} should land", "have {r} land", "let {r} land", "make {r} land",
    "{r} performs a landing", "{r} lands safely", "get {r} back on the ground", "{r} sets down",
    "{r} lands on the ground", "{r} initiates landing", "{r} does a landing", "{r} go and land",
    "{r} please land", "{r} lands immediately", "{r} has landed", "{r} is landing",
    "descend and land", "{r} comes down", "{r} landing", "{r} gets down to the ground",
]
LAND_AT = ["{r} lands at {p}", "land at {p}", "{r} touches down at {p}", "land {r} at {p}",
           "{r} goes to {p} and lands", "{r} sets down at {p}"]
HOME = [
    "{r} returns to the start", "{r} returns home", "{r} {go} home", "{r} comes back home",
    "{r} {go} back to the start", "{r} returns to its starting point",
    "{r} returns to the starting position", "{r} {go} back to where it started", "{r} comes back",
    "{r} returns to base", "return to base", "return home", "go home", "come back",
    "{r} returns to launch", "rtl", "{r} rtl", "return to launch", "{r} heads back home",
    "{r} {go} back home", "{r} returns to its start position",
    "{r} {go} back to its initial position", "{r} {go} back", "go back to the start",
    "{r} returns to where it took off", "{r} comes back to the start", "bring {r} back home",
    "send {r} home", "{r} heads back to base", "{r} {go} back to its home position",
    "return {r} to the start", "{r} {go} back where it came from", "{r} returns to the beginning",
    "{r} {go} back to the launch point", "{r} returns to its original position",
    "{r} returntostart", "returntostart", "{r} {go} back to base", "{r} has to come back home",
    "{r} returns", "come back to the start point", "{r} return to home",
]
HOLD = [
    "{r} hovers for {d}", "{r} holds position for {d}", "{r} waits for {d}", "{r} waits {d}",
    "wait {d}", "hold for {d}", "hover for {d}", "{r} stays where it is for {d}",
    "{r} stays in place for {d}", "{r} pauses for {d}", "pause for {d}", "{r} holds for {d}",
    "{r} remains in place for {d}", "{r} stops for {d}", "{r} stands still for {d}",
    "{r} keeps its position for {d}", "{r} hovers in place for {d}", "{r} waits there for {d}",
    "stay there for {d}", "{r} holds its position for {d}", "{r} loiters for {d}",
    "{r} idles for {d}", "hold position {d}", "{r} stays put for {d}",
    "{r} hangs in the air for {d}", "{r} holds on for {d}", "{r} waits here {d}",
    "{r} hover {d}", "{r} hold {d}", "{r} waits for {d} there", "{r} stays still {d}",
    "{r} stops and waits for {d}", "{r} keeps hovering for {d}", "{r} remains for {d}",
    "let {r} wait for {d}", "have {r} hover for {d}", "{r} rests for {d}",
]
HOLD_BARE = ["{r} hovers in place", "{r} waits", "{r} holds position", "{r} stops",
             "{r} stays there", "hover", "{r} pauses", "{r} keeps still", "{r} waits a bit"]
DURATIONS = [("{v} seconds", 1), ("{v} s", 1), ("{v} sec", 1), ("{v} secs", 1),
             ("{v} second", 1), ("{v} minutes", 60), ("{v} min", 60)]


@dataclass(frozen=True)
class Clause:
    text: str
    label: str  # the clause classifier's class (multibot.nlu.intent.LABELS)
    tasks: tuple[dict, ...]  # the task codes it stands for
    refuse: bool = False  # the robots cannot carry it out


class Generator:
    """Draws clauses and commands; robot names come from the library's aliases."""

    def __init__(self, library: CompetencyLibrary, rng: Rng) -> None:
        self.lib = library
        self.rng = rng
        self.h = library.arena.half_extent
        self.alt_max = library.robots["uav"].limits.altitude_max or 10.0
        self.names = {r: [a for a in spec.aliases] + [r] for r, spec in library.robots.items()}

    # -- small draws ---------------------------------------------------------------------------
    def pick(self, items: Sequence[T]) -> T:
        return items[int(self.rng.integers(len(items)))]

    def p(self, prob: float) -> bool:
        return bool(self.rng.random() < prob)

    def robot(self, name: str) -> str:
        alias = str(self.pick(self.names[name]))
        if alias in ("uav", "ugv") and self.p(0.5):
            alias = alias.upper()
        det = self.pick(["the ", "the ", "the ", "", "our ", "your "])
        return f"{det}{alias}"

    def coord(self, valid: bool = True) -> float:
        if valid:
            v = float(self.rng.uniform(-self.h, self.h))
        else:
            v = float(self.rng.uniform(self.h + 0.3, 60)) * (1 if self.p(0.5) else -1)
        kind = self.rng.random()
        if kind < 0.6:
            return float(int(round(v))) if abs(round(v)) <= self.h or not valid else float(int(v))
        if kind < 0.85:
            half = round(v * 2) / 2
            return half if abs(half) <= self.h or not valid else float(int(v))
        return round(v, 1) if abs(round(v, 1)) <= self.h or not valid else float(int(v))

    def num_text(self, v: float, words_ok: bool = True) -> str:
        whole = float(v).is_integer()
        if whole and words_ok and abs(v) <= 20 and self.p(0.25):
            w = WORDS[int(abs(v))]
            return (str(self.pick(["minus ", "negative "])) + w) if v < 0 else w
        s = str(int(v)) if whole else f"{v:g}"
        if v < 0 and self.p(0.2):
            s = "\u2212" + s[1:]
        if v < 0 and self.p(0.15):
            s = "minus " + s[1:]
        return s

    def point_text(self, x: float, y: float, z: float | None = None) -> str:
        X, Y = self.num_text(x), self.num_text(y)
        Z = self.num_text(z) if z is not None else None
        forms = ["({X}, {Y})", "({X},{Y})", "{X}, {Y}", "[{X}, {Y}]", "x = {X}, y = {Y}",
                 "x {X} y {Y}", "x: {X}, y: {Y}", "x={X} y={Y}", "（{X}，{Y}）", "( {X} , {Y} )",
                 "x {X} and y {Y}", "x equals {X}, y equals {Y}", "{X},{Y}"]
        if Z is not None and self.p(0.5):
            form = str(self.pick(["({X}, {Y}, {Z})", "{X}, {Y}, {Z}", "x {X} y {Y} z {Z}",
                                  "x = {X}, y = {Y}, z = {Z}"]))
            return form.format(X=X, Y=Y, Z=Z)
        return str(self.pick(forms)).format(X=X, Y=Y)

    def point_phrase(self, pt: str) -> str:
        head = str(self.pick(["", "", "the point ", "point ", "coordinates ", "the position ",
                              "the location ", "the coordinate ", "position ", "the spot ",
                              "location ", "the coordinates "]))
        return head + pt

    def alt_text(self, a: float) -> str:
        unit = str(self.pick([" m", " meters", " metres", "m", " meter", " meters"]))
        num = self.num_text(a)
        return num + (unit if unit.startswith(" ") or num[-1].isdigit() else " m")

    def digit_phrase(self, n: int) -> str:
        d = self.num_text(n)
        form = str(self.pick(["the number {d}", "number {d}", "digit {d}", "the digit {d}",
                              "the {d}", "{d}", "landmark {d}", "the landmark {d}",
                              "the landmark with the number {d}", "the number {d} landmark",
                              "marker {d}", "the sticker with {d}", "landmark number {d}",
                              "the number {d} sign", "the digit {d} on the ground"]))
        return form.format(d=d)

    def duration(self, valid: bool = True) -> tuple[float, str]:
        """(seconds, text): ``5 seconds``, ``ten s``, ``2 minutes``, ``a minute``."""
        if self.p(0.08):
            return (60.0, "a minute") if valid else (3600.0, "an hour")
        form, scale = self.pick(DURATIONS)
        if scale == 60:
            v = float(self.pick([1, 2, 3, 5, 10])) if valid else float(self.pick([15, 20, 30]))
        else:
            v = float(self.pick([1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 30, 45, 90])) if valid \
                else float(self.pick([700, 1000, 2000, 5000]))
        return v * scale, str(form).format(v=self.num_text(v, words_ok=v <= 20))

    def altitude(self, valid: bool = True) -> float:
        if valid:
            return float(self.pick([1, 1.5, 2, 2.5, 3, 3, 4, 5, 5, 6, 7, 8, 9, 10]))
        return float(self.pick([11, 12, 15, 20, 25, 30, 50, 100]))

    def digit(self, valid: bool = True) -> int:
        if valid:
            return int(self.rng.integers(1, 10))
        return int(self.pick([0, 10, 11, 12, 13, 15, 20]))

    # -- clauses -------------------------------------------------------------------------------
    def _fill(self, template: str, robot: str | None, *, go: list | None = None,
              **slots: str) -> str:
        r = self.robot(robot) if robot else "it"
        go_pair = self.pick(go or GO_ANY)
        text = template.replace("{go0}", str(go_pair[1])).replace("{go}", str(go_pair[0]))
        if "{r}" not in text and robot:
            self.rng.random()  # a draw that keeps the seeded stream (and the committed data) as is
        return text.format(r=r, **slots)

    def clause(self, kind: str, robot: str | None = None, *, valid: bool = True) -> Clause:
        """One clause of ``kind`` (an action label); ``valid=False`` breaks one value."""
        uav_tpl = self.robot("uav")
        if kind == "takeoff":
            if self.p(0.45):
                a = self.altitude(valid)
                bare = a.is_integer() and self.p(0.15)  # "take off to 6"
                alt = self.num_text(a) if bare else self.alt_text(a)
                text = self._fill(str(self.pick(TAKEOFF_ALT)), robot or "uav", a=alt)
                return Clause(text, "TAKEOFF", ({"robot": "uav", "task": "takeoff",
                                                 "params": {"altitude": a}},), not valid)
            text = self._fill(str(self.pick(TAKEOFF)), robot or "uav")
            return Clause(text, "TAKEOFF", ({"robot": "uav", "task": "takeoff", "params": {}},))
        if kind in ("goToPoint", "goPosition"):
            rname = "uav" if kind == "goToPoint" else "ugv"
            x, y = self.coord(valid or self.p(0.5)), self.coord()
            if not valid and abs(x) <= self.h:
                y = self.coord(False)
            if self.p(0.5):
                x, y = y, x
            z = None
            if rname == "uav" and self.p(0.25):
                z = self.altitude(valid or abs(x) > self.h or abs(y) > self.h)
            go = GO_ANY + (GO_AIR if rname == "uav" else GO_GROUND) * 2
            pt_text = self.point_text(x, y, z if self.p(0.4) else None)
            tpl = str(self.pick(POINT))
            text = self._fill(tpl, robot or rname, go=go, p=self.point_phrase(pt_text))
            if z is not None and "{Z}" not in pt_text and str(z) not in pt_text.split(",")[-1]:
                if text.count("(") <= 1 and not pt_text.count(",") >= 2 and " z " not in pt_text:
                    text += self._fill(str(self.pick(POINT_Z_SUFFIX)), None, a=self.alt_text(z))
            params: dict = {"x": x, "y": y}
            if z is not None:
                params["z"] = z
            return Clause(text, "POINT", ({"robot": rname, "task": kind, "params": params},),
                          not valid)
        if kind == "searchNum":
            n = self.digit(valid)
            text = self._fill(str(self.pick(SEARCH)), robot or "uav", n=self.digit_phrase(n))
            return Clause(text, "SEARCH", ({"robot": "uav", "task": "searchNum",
                                            "params": {"number": n}},), not valid)
        if kind == "goToNum":
            n = self.digit(valid)
            go = GO_ANY + GO_GROUND * 2
            text = self._fill(str(self.pick(NUMGO)), robot or "ugv", go=go, n=self.digit_phrase(n))
            return Clause(text, "NUMGO", ({"robot": "ugv", "task": "goToNum",
                                           "params": {"number": n}},), not valid)
        if kind == "goToUavLoc":
            go = GO_ANY + GO_GROUND * 2
            u = uav_tpl if self.p(0.85) else "it"
            text = self._fill(str(self.pick(UNDER)), robot or "ugv", go=go, u=u)
            return Clause(text, "UNDER", ({"robot": "ugv", "task": "goToUavLoc", "params": {}},))
        if kind == "ref":
            go = GO_ANY + GO_GROUND
            return Clause(self._fill(str(self.pick(REF)), robot or "ugv", go=go), "REF", ())
        if kind == "land":
            if self.p(0.2):
                x, y = self.coord(valid), self.coord()
                text = self._fill(str(self.pick(LAND_AT)), robot or "uav",
                                  p=self.point_phrase(self.point_text(x, y)))
                return Clause(text, "LAND", ({"robot": "uav", "task": "goToPoint",
                                              "params": {"x": x, "y": y}},
                                             {"robot": "uav", "task": "land", "params": {}}),
                              not valid)
            text = self._fill(str(self.pick(LAND)), robot or "uav")
            return Clause(text, "LAND", ({"robot": "uav", "task": "land", "params": {}},))
        if kind == "home":
            rname = robot or str(self.pick(["uav", "ugv"]))
            go = GO_ANY + (GO_AIR if rname == "uav" else GO_GROUND)
            tpl = str(self.pick(HOME))
            while rname == "ugv" and "took off" in tpl:
                tpl = str(self.pick(HOME))
            text = self._fill(tpl, rname, go=go)
            return Clause(text, "HOME", ({"robot": rname, "task": "returnToStart",
                                          "params": {}},))
        if kind == "hold":
            rname = robot or str(self.pick(["uav", "ugv"]))
            if self.p(0.1):
                text = self._fill(str(self.pick(HOLD_BARE)), rname)
                return Clause(text, "HOLD", (), True)
            secs, text_d = self.duration(valid)
            tpl = str(self.pick(HOLD))
            if rname == "ugv":
                tpl = tpl.replace("hovers", "waits").replace("hover", "wait").replace(
                    "hangs in the air", "waits")
            text = self._fill(tpl, rname, d=text_d)
            return Clause(text, "HOLD", ({"robot": rname, "task": "hold",
                                          "params": {"seconds": secs}},), not valid)
        if kind == "none":
            text = self._fill(str(self.pick(NONE)), robot or str(self.pick(["uav", "ugv"])),
                              a=self.alt_text(self.altitude()), d=self.num_text(self.digit()))
            return Clause(text, "NONE", ())
        if kind == "unknown":
            r = robot or str(self.pick(["uav", "ugv"]))
            tpl = str(self.pick(UNKNOWN))
            if tpl.startswith("{r} ") and self.p(0.4):  # imperative: "pick up the box"
                tpl = imperative(tpl[4:])
            text = self._fill(tpl, r, u=uav_tpl, v=self.robot("ugv"),
                              n=self.digit_phrase(self.digit()),
                              p=self.point_phrase(self.point_text(self.coord(), self.coord())))
            return Clause(text, "UNKNOWN", (), True)
        raise ValueError(f"unknown clause kind {kind!r}")

    def ground_flies(self) -> Clause:
        """A ground robot asked to fly: refused."""
        r = str(self.pick(["ugv"]))
        if self.p(0.5):
            c = self.clause("takeoff", r)
            if not any(n in c.text.lower() for n in self.names[r]):
                c = Clause(f"{self.robot(r)}, {c.text}", c.label, c.tasks)
        else:
            x, y = self.coord(), self.coord()
            tpl = str(self.pick(["{r} flies to {p}", "{r} hovers over {p}", "fly {r} to {p}",
                                 "{r} flies over to {p}", "{r} climbs to {a}",
                                 "{r} flies up to {a}", "{r} soars to {p}"]))
            c = Clause(tpl.format(r=self.robot(r), p=self.point_phrase(self.point_text(x, y)),
                                  a=self.alt_text(self.altitude())), "POINT", ())
        return Clause(c.text, c.label, (), True)


def imperative(phrase: str) -> str:
    """``picks up the box`` -> ``pick up the box`` (the first word to its base form)."""
    verb, _, rest = phrase.partition(" ")
    if verb == "does":
        verb = "do"
    elif verb.endswith("ies"):
        verb = verb[:-3] + "y"
    elif verb.endswith(("ches", "shes", "sses", "xes")):
        verb = verb[:-2]
    elif verb.endswith("s") and not verb.endswith("ss"):
        verb = verb[:-1]
    return f"{verb} {rest}".strip()


def template_words() -> frozenset[str]:
    """Every word of the phrase templates (the parser reads them as known words)."""
    words: set[str] = set()
    for value in globals().values():
        if isinstance(value, list) and value and all(isinstance(v, str) for v in value):
            for text in value:
                words.update(w for w in re.findall(r"[a-z]+", text.lower()))
    return frozenset(words)
