"""Command text normalisation for the semantic parser (deterministic, no model).

Steps, in order: Unicode NFKC plus the CJK / typographic punctuation table of the Clue Core
(``multibot.core.preprocess.normalize_punctuation``), Chinese words to English
(``multibot.nlu.chinese``), lower case, task codes as words (``searchNum(3)`` ->
``searchnum 3``, ``uav.land``), a robot name glued to a number (``drone3``, ``uav #2``) as a
robot index token (``ridx`` + the digits as letters a-j, read back by the parser, so that the
number is never an altitude or a digit), tokenisation into numbers,
words and marks, spelling correction of domain words (Damerau-Levenshtein distance, Damerau
1964, against a domain lexicon; only words that are not English words themselves), and number
words to numerals (``minus three point five`` -> ``-3.5``, ``twenty five`` -> ``25``).
"""

from __future__ import annotations

import re
from collections.abc import Callable
from functools import cache

from multibot.core.preprocess import normalize_punctuation
from multibot.nlu.chinese import to_english
from multibot.nlu.document import plain_text
from multibot.nlu.guards import FOREIGN_AGENTS

_TOKEN = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?|\d+(?:\.\d+)?|[a-z]+(?:'[a-z]+)?|[^\sa-z0-9]")

UNITS = {
    "zero": 0, "oh": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6,
    "seven": 7, "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13,
    "fourteen": 14, "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18,
    "nineteen": 19,
}
TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fifty": 50, "sixty": 60, "seventy": 70,
        "eighty": 80, "ninety": 90, "hundred": 100}
NEGATIVE = {"minus", "negative"}
_LETTERS = "abcdefghijklmnopqrstuvwxyz"

# Words of the domain that typos are corrected to (robot aliases are added from the library).
LEXICON = frozenset("""
take takes taking took off takeoff lift lifts launch launches airborne ascend climb climbs
fly flies flying flew hover hovers soar go goes going head heads move moves drive drives driving
travel travels navigate navigates reach reaches proceed proceeds return head
search searches searching find finds finding look looks looking locate locates seek scan hunt
number numbers digit digits landmark landmarks marker sticker
point position location coordinate coordinates spot place target
under underneath below beneath
altitude height meter meters metre metres high
then after before once finally first next afterwards please
drone drones quadcopter quadrotor copter multicopter aircraft flyer uav
car rover vehicle ground robot cart truck buggy ugv
equals equal there where it your our the my
land lands landing landed touch hover hovers hovering hold holds wait waits waiting pause
return returns home start starting back seconds second minutes minute stay stays
""".split())

# Words that the tokenizer knows as English words but are common typos here.
_FORCED = {"tak": "take", "of": None, "flys": "flies", "dron": "drone", "numbr": "number"}

# Task codes of the competency library typed as verbs (lower case, as the tokenizer sees them).
TASK_CODES = frozenset({"takeoff", "gotopoint", "searchnum", "goposition", "gotouavloc",
                        "gotonum", "returntostart", "land", "hold", "rtl"})
# Spoken hesitations and chat interjections: they say nothing, so they are dropped ("um", "lol")
DISFLUENCIES = frozenset("""um umm ummm uh uhh uhm er erm hmm hm mm ah lol lmao rofl haha hehe
gg btw yo bro dude mate vroom wow yay woo woohoo whee yippee hooray beep boop lah leh lor meh
ta oi innit eh righto""".split())
# Courtesy words of other languages that English speakers mix in ("por favor", "danke")
FOREIGN_COURTESY = frozenset("""por favor gracias porfa danke bitte merci arigato arigatou
onegai onegaishimasu kudasai shukriya dhanyavaad dhanyavad kripya shukran spasibo pozhaluysta
pozhaluista grazie prego obrigado xiexie namaste salaam""".split())
# Chat spellings of English words, read as the words ("can u", "alt 8 m")
CHAT_WORDS = {"u": "you", "ur": "your", "r": "are", "thx": "thanks", "tnx": "thanks",
              "wanna": "want to", "gonna": "going to", "gotta": "got to", "cuz": "because",
              "coz": "because", "alt": "altitude", "asap": "now", "rtb": "return to base",
              "rth": "return to home", "agl": "", "numeral": "number", "numerals": "numbers",
              "him": "it", "her": "it", "id": "number", "n": "and", "ya": "you", "yer": "your",
              "gonnae": "going to", "tae": "to", "doon": "down", "revert": "return",
              "reverts": "returns", "hustle": "hurry", "rv": "meet", "intimate": "tell"}
# An item marker that opens a sentence: "1)", "2.", "step 3:", "task 2)", "exercise 4:".
# Its number is no value of the task, so the marker is a sentence boundary and nothing else.
_ITEM = re.compile(r"(?:^|(?<=[.!?;)]\s))\s*(?:(?:step|task|exercise|trial|item|part|stage|"
                   r"phase|question)\s*)?\(?\d{1,2}\s*[:).](?=\s+[a-z(\"'])")
# A heading before a colon that opens a sentence ("lab sheet, step 1:", "note:"): dropped when
# none of its words is a word of the domain (a robot, a task, x / y / z: "uav: land" stays)
_HEADING = re.compile(r"(?:^|(?<=[.!?;]\s))(\s*)([a-z][a-z ,'-]{0,40}?(?:\s+\d{1,2})?)\s*:(?=\s)")
# The centre of the arena, which is the origin of its frame ("the very centre", "the middle
# of the field"); "middle" alone only after "to / at the"
_AREA = r"(?: of the (?:arena|field|map|area|grid|room|square|court))"
_CENTRE = (rf"\b(?:the )?(?:very |exact )?(?:(?:arena|field|map)(?:'s)? )?"
           rf"(?:centre|center){_AREA}?\b"
           rf"|(?<=\b(?:to|at) )the (?:very |exact )?middle{_AREA}?\b"
           rf"|\bthe (?:very |exact )?middle{_AREA}\b")
# Abbreviations that open a line as a heading ("cmd: takeoff"), dropped as headings are
HEADING_ABBREVIATIONS = frozenset({"cmd", "msg", "nb", "ps", "fyi", "req", "todo", "re", "info",
                                   "obj", "ack", "txt", "op", "ops"})
PURPOSE_HEADINGS = frozenset({"mission", "purpose", "goal", "objective", "aim", "job", "plan",
                              "background", "context", "situation", "intent"})
# A decimal comma ("2,5 m" is 2.5 m): directly before a unit of length with no space after the
# comma (a point "(2, 5)" and "fly to 3,4 at 5 m" keep their comma), and in the value of an axis
# label where the sentence labels two axes ("x = -3,5 and y = 2"; "x=3,y=4" is two values)
_DECIMAL_UNIT = re.compile(r"(?<![\d.,(])(-?\d+),(\d{1,2})(?=\s*(?:m|cm|mm|meters?|metres?|mtrs?|"
                           r"centimet(?:er|re)s?)\b)")
_AXIS_LABEL = re.compile(r"(?<![\w,])(?<!, )([xyz])\s*[=:]")
_AXIS_DECIMAL = re.compile(r"(?<![\w,])(?<!, )([xyz]\s*[=:]\s*-?\d+),(\d+)(?![\d,]|\.\d)")
_ARROW = re.compile(r"\s*(?:->|=>|→)\s*")
# Verbs of motion an arrow may follow as "to" ("go -> (1, 2)")
_ARROW_TO = re.compile(r"\b(?:go|goes|goto|fly|flies|drive|drives|move|moves|navigate|nav|head|"
                       r"heads|travel|proceed|send|return|returns)\s*$")
INDEX_PREFIX = "ridx"  # robot index token: ridx + digits as letters (drone3 -> drone ridxd)
_UNIT_AFTER = r"(?!\s*(?:m\b|meters?\b|metres?\b|mtrs?\b|,\s*-?\d|and\b|then\b|\.\d|\d))"


def index_token(number: str) -> str:
    return INDEX_PREFIX + "".join("abcdefghij"[int(c)] for c in number)


def index_value(token: str) -> int | None:
    """The robot index a token of ``index_token`` stands for, else None."""
    if not token.startswith(INDEX_PREFIX) or len(token) == len(INDEX_PREFIX):
        return None
    rest = token[len(INDEX_PREFIX):]
    if any(c not in "abcdefghij" for c in rest):
        return None
    return int("".join(str("abcdefghij".index(c)) for c in rest))


@cache
def _english_words() -> frozenset[str]:
    """Whole words of the sentence encoder's WordPiece vocabulary (a proxy for English)."""
    try:
        from multibot.nlu.encoder import default_model_dir

        text = (default_model_dir() / "vocab.txt").read_text(encoding="utf-8")
    except Exception:  # noqa: BLE001 - the lexicon alone still corrects typos
        return frozenset()
    return frozenset(w for w in text.split() if w.isalpha())


def damerau_levenshtein(a: str, b: str) -> int:
    """Optimal string alignment distance (insert, delete, substitute, swap neighbours)."""
    d = [[0] * (len(b) + 1) for _ in range(len(a) + 1)]
    for i in range(len(a) + 1):
        d[i][0] = i
    for j in range(len(b) + 1):
        d[0][j] = j
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            cost = 0 if a[i - 1] == b[j - 1] else 1
            d[i][j] = min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost)
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                d[i][j] = min(d[i][j], d[i - 2][j - 2] + 1)
    return d[len(a)][len(b)]


class Normalizer:
    """Text -> list of normalised tokens. ``lexicon`` is extended with the robot aliases."""

    def __init__(self, extra_words: set[str] | frozenset[str] = frozenset(),
                 robot_names: set[str] | frozenset[str] | None = None) -> None:
        self.lexicon = frozenset(LEXICON | {w for a in extra_words for w in a.lower().split()}
                                 | set(UNITS) | set(TENS) | NEGATIVE)
        names_given = extra_words if robot_names is None else robot_names
        heads = sorted({a.lower().split()[-1] for a in names_given} | {"uav", "ugv"},
                       key=len, reverse=True)
        names = "|".join(re.escape(h) for h in heads)
        # "drone3", "uav-2", "ugv_1", "uav #2", "drone number 2", "drone no. 2", "drone 2 flies"
        self._index = re.compile(
            rf"\b({names})(?:(?:[-_#]|\s*#\s*|\s+(?:number|no\.?|nr\.?|num\.?)\s*)?(\d+)\b"
            rf"|\s+(\d)(?=\s*,\s*[a-z]|\s+[a-z]){_UNIT_AFTER})")
        # "drone two flies": a number word right after a robot's name is written as a digit
        # first, so that the rule above reads it as an index exactly as "drone 2 flies".
        digit_words = "|".join(w for w, v in UNITS.items() if 1 <= v <= 9)
        self._index_word = re.compile(
            rf"\b({names})(\s+(?:number\s+|no\.?\s*|#\s*)?)({digit_words})\b")
        # "the flying one", "the ground bot": the robot of the alias that word begins
        firsts: dict[str, set[str]] = {}
        for a in names_given:
            parts = a.lower().split()
            if len(parts) > 1:
                firsts.setdefault(parts[0], set()).add(a.lower())
        one_of = {w: sorted(al)[0] for w, al in firsts.items() if w not in ("robot", "unmanned")}
        self._one = re.compile(rf"\b({'|'.join(map(re.escape, one_of))})\s+(?:one|bot)\b") \
            if one_of else None
        self._one_alias = one_of
        self._robot_names = re.compile(
            r"\b(?:" + "|".join(sorted((re.escape(a.lower()) for a in names_given), key=len,
                                       reverse=True)) + r")s?\b") if names_given else None
        self._english = _english_words()
        self._cache: dict[str, str] = {}
        self._anagrams: dict[tuple[str, str], str] = {}  # the first in sorted order wins
        for cand in sorted(self.lexicon):
            self._anagrams.setdefault(_anagram_key(cand), cand)

    def _arrows(self, text: str) -> str:
        """``->``, ``=>``, ``→``: right after a robot's name or a verb of motion the arrow is
        "to" ("rover -> digit 6", "ugv -> uav_loc"); between steps it is "then" ("takeoff 2m ->
        goto (1, 1) -> land"), and before a point "then go to" ("(1,1) -> (2,2)")."""
        def arrow(m: re.Match[str]) -> str:
            before = text[:m.start()]
            if _ARROW_TO.search(before) or (
                    self._robot_names is not None and re.search(
                        rf"(?:{self._robot_names.pattern})(?:\s*(?:#|no\.?|number)?\s*\d+)?\s*$",
                        before)):
                return " to "
            # "(1,1) -> (2,2)": the next point is the next place to go to
            return " , then go to " if re.match(r"[(\[]?\s*-?\d", text[m.end():]) else " , then "
        return _ARROW.sub(arrow, text)

    def _names_robot(self, text: str) -> bool:
        return self._robot_names is not None and bool(self._robot_names.search(text))

    def _drop_items(self, text: str) -> str:
        """Item markers and headings without a domain word, as sentence boundaries."""
        text = _ITEM.sub(". ", text)
        text = _bare_items(text)
        keep = self.lexicon | TASK_CODES | {"x", "y", "z"}

        def heading(m: re.Match[str]) -> str:
            words = re.findall(r"[a-z]+", m.group(2))
            if self._names_robot(m.group(2)) or (
                    set(words) & keep and not set(words) & PURPOSE_HEADINGS):
                return m.group(0)  # "UAV:", "the ground vehicle's next job:" name who does it
            if set(words) & FOREIGN_AGENTS or set(words) & CORRECTION_HEADINGS or (
                    len(words) == 1 and words[0] not in self._english
                    and words[0] not in DISFLUENCIES and words[0] not in HEADING_ABBREVIATIONS):
                # "quadruped: goto (1, 2)", "manipulator: ...": who is addressed is no robot
                # of ours (the guard refuses it); dropping it would give the order to ours
                return m.group(0)
            # "Mission:", "Our job today:": what follows is the purpose, unless it is all
            return m.group(1) + (". purpose :" if set(words) & PURPOSE_HEADINGS else ". ")
        text = _HEADING.sub(heading, text)
        return re.sub(r"(?<![\d.])\.(?:\s*\.(?!\d))+", ".", text).lstrip(". ")

    @property
    def english(self) -> frozenset[str]:
        """Whole words of the encoder's vocabulary (what reads as English)."""
        return self._english

    def correct(self, word: str) -> str:
        """The lexicon word ``word`` is a typo of, else ``word`` itself."""
        if word in self.lexicon or not word.isalpha() or len(word) < 3 or index_value(word) \
                is not None or word in TASK_CODES:
            return word
        forced = _FORCED.get(word)
        if forced:
            return forced
        if word in self._english or word in UNITS or word in TENS or self._inflected(word):
            return word
        if word in self._cache:
            return self._cache[word]
        if len(word) == 3:  # a swap ("cra") or a dropped letter ("tae"): most 3-letter strings
            swaps = {word[:i] + word[i + 1] + word[i] + word[i + 2:] for i in range(2)}
            swaps |= {word[:i] + c + word[i:] for i in range(4) for c in _LETTERS}
            hit = sorted(swaps & self.lexicon)  # are one other edit away from some domain word
            self._cache[word] = hit[0] if hit else word
            return self._cache[word]
        anagram = self._anagrams.get(_anagram_key(word))  # "sreach": search, not reach
        if anagram is not None:
            self._cache[word] = anagram
            return anagram
        limit = 1 if len(word) <= 6 else 2
        best, best_d = word, limit + 1
        for cand in sorted(self.lexicon):
            if abs(len(cand) - len(word)) > limit:
                continue
            dist = damerau_levenshtein(word, cand)
            if dist < best_d:
                best, best_d = cand, dist
        self._cache[word] = best
        return best

    def _inflected(self, word: str) -> bool:
        """An English word with an inflection ("hurries", "zooms", "relocated")."""
        e = self._english
        return (word.endswith("ies") and word[:-3] + "y" in e) or (
            word.endswith(("s", "d")) and word[:-1] in e) or (
            word.endswith(("es", "ed")) and word[:-2] in e) or (
            word.endswith("ing") and (word[:-3] in e or word[:-3] + "e" in e))

    def tokens(self, text: str) -> list[str]:
        """Normalised tokens of ``text`` (see the module docstring)."""
        text = to_english(normalize_punctuation(plain_text(text))).lower().replace("’", "'")
        text = re.sub(r"\bi\.e\.?(?=\s|,|$)", "that is", text)
        text = re.sub(r"\be\.g\.?(?=\s|,|$)", "for example", text)
        text = decimal_commas(text)
        text = self._drop_items(text)
        if self._one is not None:
            text = self._one.sub(lambda m: self._one_alias[m.group(1)], text)
        text = self._arrows(text)
        text = re.sub(r"(?<=[a-z])_(?=[a-z])", "", text)  # go_to_num -> gotonum
        text = re.sub(r"\b(uav|ugv)\.(?=[a-z])", r"\1 ", text)  # uav.searchNum
        text = re.sub(r"\bhold\s*\(\s*(\d+(?:\.\d+)?)\s*\)", r"hold \1 seconds", text)  # hold(10)
        text = re.sub(r"\b(gotonum|searchnum|gotopoint|goposition|takeoff|hold)\s*\(\s*"
                      r"(-?\d+(?:\.\d+)?)\s*\)", r"\1 \2", text)  # searchNum(3)
        text = re.sub(r"\(\s*\)", " ", text)  # goToUavLoc()
        text = self._index_word.sub(lambda m: f"{m.group(1)}{m.group(2)}{UNITS[m.group(3)]}",
                                    text)
        text = self._index.sub(lambda m: f"{m.group(1)} {index_token(m.group(2) or m.group(3))}",
                               text)
        text = re.sub(rf"\b({'|'.join(TENS)})-(?=(?:{'|'.join(UNITS)})\b)", r"\1 ", text)  # 45
        text = re.sub(r"(?<=[a-z])-(?=[a-z])", "", text)  # take-off -> takeoff
        for pattern, repl in _PHRASES:
            text = pattern.sub(repl, text)
        text = re.sub(r"\bgoto\b", "go to", text)
        text = re.sub(r"\b(?:no|nr|num)\.\s*(?=\d)", "number ", text)  # "No. 3"
        text = re.sub(r"#\s*(?=\d)", " number ", text)  # "to #2" (a robot's "uav #2" is done above)
        # "don't forget to search", "make sure to land": the order itself
        text = re.sub(r"\b(?:do not|don't|dont|remember to|make sure to|be sure to) forget "
                      r"(?:to )?|\b(?:remember|make sure|be sure) to\b", " ", text)
        text = re.sub(r"\b(do|does|did|should|must|can|could|would)n[o']?t\b", r"\1 not", text)
        raw = _TOKEN.findall(text)
        words: list[str] = []
        for i, tok in enumerate(raw):
            if tok.endswith("'s"):
                tok = tok[:-2]
            if tok in DISFLUENCIES or tok in FOREIGN_COURTESY:
                continue
            if tok in CHAT_WORDS:
                words.extend(CHAT_WORDS[tok].split())
                continue
            if tok == "of" and words and words[-1] in ("take", "takes", "took", "taking") and (
                    i + 1 == len(raw) or not raw[i + 1].isalpha() or raw[i + 1] in
                    ("then", "and", "to", "now", "please", "first")):
                tok = "off"
            words.append(tok if tok in RADIO_DIGITS else self.correct(tok))
        return landmark_nouns(compass_points(in_metres(numbers_from_words(words))))


# Phrases said in many ways, rewritten to the one the parser reads (before tokenising)
_MAV_CMD = {"takeoff": " take off ", "land": " land ", "waypoint": " go to ",
            "returntolaunch": " return to start ", "loitertime": " hold "}
_LIGHT_NOUN = {"research": "search", "search": "search", "searching": "search",
               "takeoff": "take off", "take off": "take off", "landing": "land"}
_Repl = str | Callable[[re.Match[str]], str]
CORRECTION_HEADINGS = frozenset({"correction", "correct", "corrected"})  # "Correction: (-3, 4)"
# Nouns of a landmark before its digit ("tag 6", "numbered pad 5", "board 1"): the marker
LANDMARK_NOUNS = frozenset({"tag", "pad", "plate", "board", "placard", "signboard", "card",
                            "panel", "plaque", "target", "tile", "post"})


def landmark_nouns(tokens: list[str]) -> list[str]:
    """``tag 6`` -> ``marker 6`` (a digit 1-9 right after; "numbered" before it dropped)."""
    out: list[str] = []
    for i, tok in enumerate(tokens):
        nxt = tokens[i + 1:i + 3]
        if nxt[:1] in (["number"], ["#"]):
            nxt = nxt[1:]
        if tok in LANDMARK_NOUNS and nxt and nxt[0] in "123456789" and len(nxt[0]) == 1:
            if out[-1:] == ["numbered"]:
                out.pop()
            out.append("marker")
        else:
            out.append(tok)
    return out


_PHRASES: tuple[tuple[re.Pattern[str], _Repl], ...] = tuple((re.compile(p), r) for p, r in (
    (r"\bequals? to\b", "equals"),  # "x equal to 2.5"
    # a share ("battery at 30 %") and "no rush" are no value and no order
    (r"-?\d+(?:\.\d+)?\s*(?:%|percent\b|per cent\b)", " percent "),
    (r"\b(?:no rush|no hurry|take your time|before anything else|(?:before )?(?:the [a-z]+|we|"
     r"you|it) (?:does|do) anything(?: else)?)\b", " "),
    (r"\b(that|it|there|this|which)'d\b", r"\1 would"),  # "that'd be perfect"
    (r"\b(?:the )?eye in the sky\b", "the drone"),  # a name of the camera drone
    # formal writing: "(x, y) = (3, -2)", "(x, y, z) = (-3, 5, 6)", "is commanded to fly"
    (r"\(\s*x\s*,\s*y\s*,\s*z\s*\)\s*=\s*\(\s*(-?\d+(?:\.\d+)?)\s*,\s*(-?\d+(?:\.\d+)?)\s*,"
     r"\s*(-?\d+(?:\.\d+)?)\s*\)\s*(?:m\b)?", r"(\1, \2) at \3 m"),
    (r"\(\s*x\s*,\s*y\s*\)\s*=\s*(?=\()", " "),
    (r"\b(?:is|are) (?:commanded|instructed|ordered|tasked|requested|required|asked) to\b", " "),
    (r"\b(?:is|are) (?:dispatched|directed|sent|driven|flown|moved|navigated) (?=to\b)",
     "goes "),
    # radio procedure: who calls, "over", "out", "how copy", asking for a report
    (r"\b(?:this is|here is) (?:control|base|tower|command|ops)\b", " "),
    (r"\b(?:control|tower|base|command|ops) to\b(?= (?:the )?[a-z]+\s*[,:])", " "),
    (r"(?:[,.]|^)\s*\b(?:over and out|over|out|how copy|how do you copy)\s*(?=[.!?]|$)", " "),
    (r"\b(?:and )?report (?:your |its |the )?(?:position|grid|location|status|back)\b", " "),
    (r"\bclimb and maintain\b", "climb to"),
    (r"\bmaintain (?=-?\d|\w+ (?:metres|meters|m)\b)", "at "),
    (r"\bgrid (?=-?\d|minus|negative|zero|one|two|three|four|five|six|seven|eight|nine|"
     r"tree|fower|fife|niner)", "point "),
    # engineers' words: MAVLink command names, waypoints, nav goals, arming
    (r"\bmavcmdnav(takeoff|land|waypoint|returntolaunch|loitertime)\b",
     lambda m: _MAV_CMD[m.group(1)]),
    (r"@\s*(?=-?\d)", " at "),  # "@ 5m"
    (r"(?:[;,]\s*)?\btarget ?alt(?:itude)?\s*[:=]\s*", " to an altitude of "),  # "target_alt: 6m"
    (r"\bwp ?\d*(?=\s*(?:\(|\[|-?\d+(?:\.\d+)?\s*,))", " waypoint "),  # "WP1 (2,2)"
    (r"\bnav ?2? goal\b", "goal"), (r"\bnav(?: ?2)?(?= to\b)", "go"),  # "nav2 goal", "nav to"
    (r"\breturnto(home|launch|base|start)\b", r"return to \1"),  # "return-to-home"
    (r"\buav ?(?:loc|pos)\b", "uav location"),  # "ugv -> uav_loc"
    # arming is part of a takeoff, disarming part of a landing ("arm and take off", "arm,
    # takeoff 3m", "land in place and disarm"); spinning the rotors up is a takeoff
    (r"(?<!robot )(?<!robotic )(?<!the )(?<!an )(?<!manipulator )(?<!mechanical )"
     r"\barm(?:s|ed|ing)?\b(?:\s*(?:and|then|&|\+|,)\s*)+(?=(?:take ?off|lift off|launch|spin)\b)",
     " "),
    (r"\bspins? up(?: the (?:motors|rotors|props|propellers))?(?:\s*(?:,|and|then))*\s+"
     r"(?:go to |climb to )?hover (?:at|to)\b", "take off to"),
    (r"\bspins? up(?: the (?:motors|rotors|props|propellers))?(?:\s*(?:,|and|then))*\s+"
     r"(?=take ?off|lift off|launch)", ""),
    (r"(\bland(?:s|ing)?\b[^.;]*?)(?:\s*(?:,|and|then))*\s*\bdisarms?\b"
     r"(?: (?:the )?(?:motors|rotors|props|propellers))?", r"\1"),
    # light verbs of translated English: "effectuate a research of 9", "carry out take-off"
    (r"\b(?:effectuates?|carr(?:y|ies|ying) out|performs?|conducts?|executes?|makes?|does|do)\s+"
     r"(?:a |an |the )?(research|searching|search|takeoff|take off|landing)(?:\s+(?:of|for))?\b",
     lambda m: _LIGHT_NOUN[m.group(1)]),
    # translated English: "searches after the number 4" (sucht nach), "mount at 6 meters"
    # (monter), "its point of departure" (the start), "... and after lands" (afterwards)
    (r"\b(search(?:es|ing)?) after\b", r"\1 for"),
    (r"\bmount(?:s|ing)?(?= (?:at|to|up to) -?\d)", "climb"),
    (r"\b(?:the |its |their )?(?:position|point|place|location) of (?:origin|departure)\b",
     "the start"),
    (r"(,|\band) after (?=(?:it )?(?:lands|flies|comes|goes|returns|drives|searches|takes|"
     r"hovers|heads|moves|travels)\b(?:[^,;()]|\([^()]*\))*(?:[.!?]\s*)?$)", r"\1 then "),
    (r"\btouched ?down\b", "landed"), (r"\btouches ?down\b", "lands"),
    # "stop and wait 20 seconds": one hold ("stop" alone stays unread)
    (r"\bstop(?:\s+(?:here|there|moving|now))?(?:\s*(?:,|and|then|&))+\s*"
     r"(?=(?:wait|hold|pause|stay|loiter|hover)\b)", ""),
    # phrases of other Englishes that carry no order ("do the needful", "no worries", "can?")
    (r"\b(?:do the needful|do one thing|no worries|game on)\b", " "), (r"\bcan\s*\?", " please"),
    (r"\bstand ?by\b", "wait"),
    (r"\b(?:seconds?|secs?|duration|time)\s*[=:]\s*(\d+(?:\.\d+)?)", r"for \1 seconds"),
    (r"\bw/\s*", "with "), (r"\bb4\b", "before"),  # chat: "w/ alt 3.5m", "b4 going home"
    (r"\bwheres\b", "where is"), (r"\b(what|how|who)s\b", r"\1 is"),
    (r"\b(?:to )?wherever\b", "to where"),
    (r"\b(that|it|there|here|what|where|who|he|she)'s\b", r"\1 is"),  # "that's" (not "drone's")
    (r"\blet's\b", "let us"),
    (r"\b(to|at|for|num|nr|number|digit|landmark|alt|altitude|by)(?=-?\d)", r"\1 "),  # "to5m"
    (r"(?<=\d)-(?=[a-z])", " "),  # "a 5-second hover"
    (r"\b(?:num|nr)\b", "number"), (r"\bloc\b", "location"), (r"\bsrch\b", "search"),
    (r"\blift ?of{1,2}\b", "lift off"), (r"\btouch ?down\b", "land"), (r"\balights?\b", "land"),
    (r"\bset (?:it |yourself )?down\b", "land"), (r"\bscour\b", "search"), (r"\bcomb\b", "search"),
    (r"\b(?:about|around|roughly|approximately|approx|some)(?= -?\d)", ""),  # "about 4 metres"
    (r"\b(?:the )?(?:(?:arena|field|map)(?:'s)? )?origin(?: of the (?:arena|field|map|frame))?\b",
     " (0, 0) "),
    (r"\ba quarter of an? (minute|hour)\b", r"0.25 \1s"),
    (r"\bto where (?:it|you|they|he|she|the \w+) (?:took off|started|began|launched|"
     r"came from|set off|was launched)(?: from)?\b", "to the start"),
    # "take off search for 8" (a transcript without "and"): two steps
    (r"\b(take off|takeoff|lift off|launch)\s+(?:(?:um+|uh+|er|erm|like|so)\s+)*"
     r"(?=(?:search|find|look|locate|fly|go|land|hover)\b)", r"\1 , "),
    (r"\bcomma\b", ","),  # "three comma minus two"
    (r"\b([xyz])(?=[-+]?\d)", r"\1 "),  # "x4 y-4"
    (r"(?<![\w.])\+(?=\d)", ""),  # "+3"
    (r"(?<![\w.])-0(?![.\d])", "0"),  # "-0"
    (r"\b(?:plus|positive) (?=\d|zero|one|two|three|four|five|six|seven|eight|nine|ten)", ""),
    # "y plus 4", "negative 1.5, positive 3"
    (r"\bunder no circumstances\b", "never"),
    (r"\bno more\b", "not"),  # "no more searching"
    # "half a metre", "half minute" (not "two and a half metres")
    (r"(?<!\ba )\bhalf (?:an? )?(metres?|meters?|m|minutes?|hours?|seconds?)\b", r"0.5 \1"),
    (r"\ban? (metre|meter|minute|hour|second) and a half\b", r"1.5 \1s"),
    # a clock time or a count of people or things is no value of a task
    (r"\b\d{1,2}(?::\d\d)?\s*(?:o'clock|am|pm|a\.m\.|p\.m\.)(?![a-z])", " time "),
    (r"\b(?:the )?(?:\d+|two|three|four|five|both) of us\b", "we"),
    (r"\bwe (?:\d+|two|three|four|five)\b", "we"),
    (r"\b(?:\d+|two|three|four|five|a few|some|several) (?:things|points to make|requests)\b",
     "things"),
    # "once that's done": after the step before, which is the order as written
    (r"\b(?:once|when|after|as soon as) (?:that|this|it)(?:'s| is| has been| was)? "
     r"(?:done|finished|complete|completed|over)\b", "then"),
    (r"\b(?:once|when) (?:done|finished)\b", "then"),
    # "get airborne and, once it's up, look for 4": no second takeoff
    (r"\b(?:once|when|after) (?:it is|you are|it gets|you get|it has got) "
     r"(?:up|airborne|in the air|aloft)\b", "then"),
    (r"\b(?:once|when|after) (?:it is |it's |it has been |it was )?(?:found|located|spotted|"
     r"detected)\b", "then"),
    (r"\bafter it\b(?=\s*,?\s*(?:the|our|your)\b)", "after that"),
    (r"\bgoal (?:pose|point|position|location)\b", "waypoint"),
    (_CENTRE, " (0, 0) "),  # the arena's centre is its origin
    # "the number the drone found": the number of the last search, as "it" refers to it
    (r"\bthe (?:number|digit|landmark|marker)(?: that| which)?(?: (?:the|our|your) [a-z]+| it)? "
     r"(?:has |had |just )?(?:found|located|spotted|detected|discovered|saw)\b", "it"),
))


def decimal_commas(text: str) -> str:
    """``2,5 m`` -> ``2.5 m``, ``x = -3,5 and y = 2`` -> ``x = -3.5 and y = 2`` (see
    ``_DECIMAL_UNIT``); other commas between numbers stay as they are."""
    text = _DECIMAL_UNIT.sub(r"\1.\2", text)
    if len({m.group(1) for m in _AXIS_LABEL.finditer(text)}) >= 2:
        text = _AXIS_DECIMAL.sub(r"\1.\2", text)
    return text


def _anagram_key(word: str) -> tuple[str, str]:
    """Words with the same first letter and the same letters share the key."""
    return word[:1], "".join(sorted(word))


def _bare_items(text: str) -> str:
    """``... y=3 3) uav land``: a number with a closing bracket that closes nothing is an item
    marker, a sentence boundary (its number is no value)."""
    out: list[str] = []
    last = 0
    for m in re.finditer(r"(?<![\w.(])\d{1,2}\)(?=\s+[a-z])", text):
        before = "".join(out) + text[last:m.start()]
        if before.count("(") == before.count(")"):
            out.append(text[last:m.start()] + ". ")
            last = m.end()
    return "".join(out) + text[last:]


_LENGTH_SCALE = {"cm": 0.01, "centimetre": 0.01, "centimetres": 0.01, "centimeter": 0.01,
                 "centimeters": 0.01, "mm": 0.001, "km": 1000.0, "kilometre": 1000.0,
                 "kilometres": 1000.0, "kilometer": 1000.0, "kilometers": 1000.0,
                 "ft": 0.3048, "foot": 0.3048, "feet": 0.3048}


def in_metres(tokens: list[str]) -> list[str]:
    """Lengths in other units as metres: ``250 cm`` -> ``2.5 m``, ``40 feet`` -> ``12.19 m``
    (then refused above the ceiling), ``3 km`` -> ``3000 m`` (outside the arena)."""
    out: list[str] = []
    for tok in tokens:
        scale = _LENGTH_SCALE.get(tok)
        if scale is not None and out and _is_num(out[-1]):
            out[-1] = f"{round(float(out[-1]) * scale, 2):g}"
            out.append("m")
            continue
        out.append(tok)
    return out


_COMPASS = {"east": ("x", 1), "west": ("x", -1), "north": ("y", 1), "south": ("y", -1)}
_POINT_HEADS = frozenset({"point", "position", "coordinates", "coordinate", "location", "spot",
                          "waypoint"})
_LENGTHS = frozenset({"m", "meter", "meters", "metre", "metres"})


def compass_points(tokens: list[str]) -> list[str]:
    """``position 7 east, 1 north`` -> ``position ( 7 , 1 )``: after a word for a point or after
    "to", two values with compass words are the arena's x (east) and y (north), not a relative
    move ("fly to 3 east 4 north", "nav to east 5, north -2", "3 m north and 4 m west of the
    origin"); "fly 3 m east" and "to 3 east 4 north of the car" stay relative moves."""
    out = list(tokens)
    i = 0
    while i < len(out):
        starts = _compass_pair(out, i) is not None and (i == 0 or not _is_num(out[i - 1]))
        if out[i] in _POINT_HEADS or starts:
            head = out[i] in _POINT_HEADS
            axes: dict[str, float] = {}
            j = i + 1 if head else i
            while len(axes) < 2 and (pair := _compass_pair(out, j)) is not None:
                axis, value, k = pair
                if axis in axes:
                    break
                axes[axis] = value
                j = k
                while j < len(out) and out[j] in (",", "and") and len(axes) < 2:
                    j += 1
            centre = out[j:j + 6] in (["of", "(", "0", ",", "0", ")"],
                                      ["from", "(", "0", ",", "0", ")"])
            after_to = not head and i > 0 and out[i - 1] == "to" and (
                j >= len(out) or out[j] not in ("of", "from"))
            if len(axes) == 2 and (head or centre or after_to):  # "3 m east and 5 m north of"
                x, y = (f"{axes[a]:g}" for a in ("x", "y"))
                if centre:
                    j += 6  # "... south of the centre": the origin itself
                out[i + int(head):j] = ["(", x, ",", y, ")"]
        i += 1
    return out


def _compass_pair(out: list[str], j: int) -> tuple[str, float, int] | None:
    """``3 [m] east`` or ``east 3 [m]`` at ``out[j]``: (axis, signed value, index after)."""
    if j < len(out) and _is_num(out[j]):
        k = j + 1 + (j + 1 < len(out) and out[j + 1] in _LENGTHS)
        if k < len(out) and out[k] in _COMPASS:
            axis, sign = _COMPASS[out[k]]
            return axis, sign * float(out[j]), k + 1
    elif j + 1 < len(out) and out[j] in _COMPASS and _is_num(out[j + 1]):
        axis, sign = _COMPASS[out[j]]
        k = j + 2 + (j + 2 < len(out) and out[j + 2] in _LENGTHS)
        return axis, sign * float(out[j + 1]), k
    return None


def _is_num(tok: str) -> bool:
    return bool(re.fullmatch(r"-?\d+(?:\.\d+)?", tok))


# Radio (ICAO / NATO) digits: "niner", "fife", "fower" always; "tree" only beside a number
RADIO_DIGITS = {"niner": "nine", "fife": "five", "fower": "four", "tree": "three", "wun": "one"}
_NUMBERISH = frozenset({"grid", "number", "digit", "landmark", "marker", "minus", "negative",
                        "decimal", "point", "altitude", "metres", "meters", "m", ","})


def radio_digits(words: list[str]) -> list[str]:
    """``tree, fower`` -> ``three, four``; ``two decimal fife`` -> ``two point five``."""
    out = list(words)
    for i, w in enumerate(words):
        near = {*words[max(i - 1, 0):i], *words[i + 1:i + 2]}
        if w in RADIO_DIGITS and (w != "tree" or near & (_NUMBERISH | set(UNITS) | set(
                RADIO_DIGITS) - {"tree"}) or any(_is_num(n) for n in near)):
            out[i] = RADIO_DIGITS[w]
    for i in range(1, len(out) - 1):
        if out[i] == "decimal" and (out[i - 1] in UNITS or _is_num(out[i - 1])):
            out[i] = "point"
    return out


_DIGIT_WORDS = {w: str(v) for w, v in UNITS.items() if v < 10}
_SPOKEN_UNITS = frozenset({"metres", "meters", "metre", "meter", "m", "seconds", "second", "s",
                           "minutes"})


def spoken_digits(words: list[str]) -> list[str]:
    """Digits said one by one before a unit are one number: ``one five metres`` -> ``15``
    (radio), never the point (1, 5)."""
    out: list[str] = []
    i = 0
    while i < len(words):
        j = i
        while j < len(words) and words[j] in _DIGIT_WORDS:
            j += 1
        if j - i >= 2 and words[j:j + 1] and words[j] in _SPOKEN_UNITS and (
                words[i - 1:i] != [","]):
            out.append(str(int("".join(_DIGIT_WORDS[w] for w in words[i:j]))))
            i = j
            continue
        out.append(words[i])
        i += 1
    return out


def numbers_from_words(words: list[str]) -> list[str]:
    """Number words to numerals: ``minus``/``negative`` signs, tens + units, ``point`` decimals."""
    words = spoken_digits(radio_digits(words))
    out: list[str] = []
    i = 0
    while i < len(words):
        w = words[i]
        sign = ""
        j = i
        if w in NEGATIVE and i + 1 < len(words) and (
                words[i + 1] in UNITS or words[i + 1] in TENS or _is_num(words[i + 1])):
            sign, j = "-", i + 1
        value, j2 = _read_number(words, j)
        if value is None:
            out.append(w)
            i += 1
            continue
        if sign and value.startswith("-"):
            value = value[1:]
        if words[j2:j2 + 3] in (["and", "a", "half"], ["and", "one", "half"]) and "." not in value:
            value, j2 = f"{value}.5", j2 + 3  # "one and a half metres"
        out.append(sign + value)
        i = j2
    return out


def _read_number(words: list[str], i: int) -> tuple[str | None, int]:
    """A number starting at ``words[i]`` (numeral or words): (text, index after it)."""
    if i >= len(words):
        return None, i
    w = words[i]
    if _is_num(w):
        return w, i + 1
    if w not in UNITS and w not in TENS:
        return None, i
    if w == "oh":  # only as a digit inside a number
        return None, i
    total, i = _below_hundred(words, i)
    if i < len(words) and words[i] == "hundred" and 0 < total < 10 and w != "hundred":
        total, i = total * 100, i + 1  # "two hundred and fifty" -> 250
        k = i + 1 if i + 1 < len(words) and words[i] == "and" else i
        if k < len(words) and words[k] != "hundred" and (words[k] in TENS or (
                words[k] in UNITS and words[k] != "oh")):
            rest, i = _below_hundred(words, k)
            total += rest
    text = str(total)
    if i + 1 < len(words) and words[i] == "point" and (words[i + 1] in UNITS):
        digits = ""
        i += 1
        while i < len(words) and words[i] in UNITS and UNITS[words[i]] < 10:
            digits += str(UNITS[words[i]])
            i += 1
        text = f"{text}.{digits}"
    return text, i


def _below_hundred(words: list[str], i: int) -> tuple[int, int]:
    """Tens and units from ``words[i]`` (a number word): (value, index after it)."""
    w = words[i]
    if w in TENS:
        total = TENS[w]
        i += 1
        if w != "hundred" and i < len(words) and words[i] in UNITS and 0 < UNITS[words[i]] < 10:
            total += UNITS[words[i]]
            i += 1
        return total, i
    return UNITS[w], i + 1
