"""What a command says besides its orders (deterministic rules on normalised tokens).

Operators wrap orders in talk: a circumstance or a remark that asks for nothing ("now that the
batteries have been swapped, ...", "... that's where the survivor is!"), a report of what is
done ("the drone already found number 5, so ..."), a call to everyone ("both of you, move!"),
and sometimes they take the order back ("..., but let's not do that for now", "never mind").
The parser drops remarks, circumstances and calls to everyone as talk; reports, questions and
purpose sentences are context (no step, but what "it" refers to); a take-back refuses the whole
command. Each rule is narrow on purpose: a piece that holds a value is never talk, and one that
names a robot only as a remark with "is" and no modal ("that is where the car is"), so nothing
that could be an order is dropped by them.
"""

from __future__ import annotations

# Two words that open a circumstance rather than an order ("when you get a chance, ...").
CIRCUMSTANCES = frozenset({("now", "that"), ("when", "you"), ("whenever", "you"), ("if", "you"),
                           ("if", "possible"), ("once", "you"), ("when", "ready"),
                           ("as", "discussed"), ("as", "planned"), ("in", "case"),
                           ("so", "that"), ("just", "so")})
# Words that open a remark ("that's where...", "we need eyes up there", "(when) you get a
# chance"): talk when the classifier sees no task in it or it holds no word of the domain
# beyond function words ("we need to take off now" and "it lands" stay orders).
REMARKS = frozenset({"we", "we're", "we've", "that", "it", "there", "this", "these", "those",
                     "they", "they're", "since", "because", "you", "is", "if", "using", "with",
                     "via"})
# Function words of the domain lexicon that do not make a remark an order.
LEXICON_FUNCTION = frozenset({"there", "where", "it", "your", "our", "the", "my", "then", "after",
                              "before", "once", "finally", "first", "next", "afterwards",
                              "please", "equals", "equal"})
COPULAS = frozenset({"is", "was", "are", "were"})
MODALS = frozenset({"has", "have", "must", "should", "needs", "need", "will", "shall", "can"})
STATES = frozenset({"in", "place", "position", "ready", "done", "finished", "set", "there",
                    "here", "back", "on", "ground", "landed", "parked", "idle",
                    "still", "stopped", "already"})
# A report of what is done: one of these with a verb of the past or the present.
REPORT_MARKERS = frozenset({"already", "earlier", "previously"})
SIGHTINGS = frozenset({"reported", "sighted", "seen", "spotted", "known"})  # "victim seen near 3"
REPORT_VERBS = frozenset({"found", "has", "have", "had", "was", "were", "is", "are", "took",
                          "went", "reached", "landed", "located", "spotted", "did", "flew",
                          "drove", "got", "arrived", "saw", "knows", "searched", "logged",
                          "recorded", "mapped", "marked", "identified"})
# Narration of what someone said or did, which is no order ("yesterday he told the drone ...")
NARRATION_TIMES = frozenset({"yesterday"})
NARRATORS = frozenset({"he", "she", "someone", "somebody", "friend", "colleague", "boss",
                       "they"})
NARRATION_VERBS = frozenset({"told", "said", "asked", "ordered", "wanted", "suggested", "says",
                             "tells"})
# Words that take back what was asked ("never mind", "scratch that", "let's not do that").
TAKE_BACK_PAIRS = frozenset({("never", "mind"), ("scratch", "that"), ("forget", "it"),
                             ("forget", "that"), ("forget", "about"), ("cancel", "that"),
                             ("cancel", "it"), ("let", "not"), ("lets", "not"), ("us", "not"),
                             ("ignore", "that"),
                             ("disregard", "that"), ("actually", "no"), ("no", "wait"),
                             ("wait", "no"), ("second", "thought"), ("not", "anymore")})
TAKE_BACK_WORDS = frozenset({"cancel", "abort", "disregard", "nevermind", "cancelled", "canceled",
                             "scrapped", "postponed", "aborted"})
# A piece that corrects what was just said ("fly to 3, 4. No, 4, 3."): what follows replaces
# the value or the step before it; with nothing after it, a take-back.
CORRECTIONS = frozenset({("no",), ("no", "wait"), ("wait", "no"), ("correction",), ("sorry",),
                         ("i", "mean"), ("no", "sorry"), ("sorry", "no"), ("make", "that"),
                         ("or", "rather"), ("rather",), ("actually",), ("actually", "no"),
                         ("no", "no"), ("oops",), ("wrong",), ("my", "mistake"), ("my", "bad"),
                         ("sorry", "i", "mean"), ("no", "i", "mean"), ("correction", "no")})
# A call to every robot, without a task of its own ("both of you move!", "all robots, go")
GROUP_WORDS = frozenset({"both", "all", "everyone", "everybody", "guys", "team", "robots"})
GROUP_CALL = GROUP_WORDS | frozenset({"of", "you", "move", "go", "now", "get", "going",
                                      "together", "two", "the", "let", "please", "ok", "okay",
                                      "hey", "right"})
# Obstacle avoidance asked for in words: every motion plans around obstacles already
AVOID_WORDS = frozenset({"avoid", "avoiding", "around", "dodge", "dodging", "plan", "planning",
                         "past", "careful", "carefully", "without", "hitting", "bumping", "into"})
OBSTACLES = frozenset({"obstacle", "obstacles", "box", "boxes", "wall", "walls", "crate",
                       "crates", "anything", "things"})
# A sentence that asks about something ("did the car reach number 4?", "how long does the drone
# take to fly to (5, 5)?") is no order: what it names is context, as a report's. "where is 5?"
# is the paper's way of asking for a search, and "can / could / would you ...?" are requests.
QUESTION_WORDS = frozenset({"did", "does", "do", "is", "are", "was", "were", "has", "have", "had",
                            "how", "what", "why", "which", "who", "whose", "whether", "when"})
REQUEST_OPENINGS = (("do", "you", "mind"), ("how", "about"), ("is", "it", "possible"),
                    ("are", "you", "able"), ("is", "there", "any", "way"))
REQUEST_MODALS = frozenset({"can", "could", "would", "will"})
# A purpose, then the steps: "we need to verify ...", "let's check ..." (verbs of no task here)
PURPOSE_OPENINGS = (("we", "need", "to"), ("we", "want", "to"), ("we", "have", "to"),
                    ("we", "must"), ("let",), ("let", "us"), ("the", "plan", "is", "to"),
                    ("the", "goal", "is", "to"), ("the", "idea", "is", "to"), ("i", "want", "to"),
                    ("our", "job", "is", "to"))
PURPOSE_VERBS = frozenset({"verify", "inspect", "check", "confirm", "investigate", "mark", "test",
                           "survey", "explore", "examine", "assess", "study", "observe",
                           "monitor", "map", "see", "learn", "know", "understand", "find",
                           "figure", "make", "validate", "evaluate", "document"})
SENTENCE_MARKS = frozenset({".", "!", "?", ";"})
# Small talk that carries no order ("lovely weather today", "weather looks fine")
SMALL_TALK = frozenset("""weather sky sun sunny rain rainy raining windy wind cloudy cold hot warm
lovely beautiful nice fine today tonight day week weekend anyway looks seems feels going things
outside here lunch coffee break bit strong battery low getting running late""".split())
TASK_LABELS = frozenset({"NONE", "UNREAD", "UNKNOWN"})  # the labels of no task
# How things stand: words of state that end a remark, nouns of alarms that open one, subjects,
# and the verbs of a statement (copulas, auxiliaries, saying, thinking)
STATE_WORDS = frozenset("""ready here clear done over starting started finished complete set low
hot live busy alarm alert warning check inspection progress nominal green go rolling change
""".split())
STATE_LEXICON = frozenset({"ready", "check", "starting", "set", "spot", "done", "finished", "here",
                           "there", "over"})  # domain words that also say how things stand
ALARM_NOUNS = frozenset({"battery", "alarm", "warning", "emergency", "alert", "fire", "gust",
                         "wind", "person", "people", "someone", "somebody", "intruder"})
SUBJECTS = frozenset({"someone", "somebody", "everyone", "everybody", "nobody", "he", "she",
                      "they", "it", "there", "people", "person"})
DETERMINERS = frozenset({"the", "a", "an", "our", "your", "my", "this", "that", "his", "her",
                         "their"})
STATEMENT_VERBS = COPULAS | frozenset({"will", "would", "has", "have", "had", "says", "said",
                                       "told", "thinks", "wants", "reported", "reports",
                                       "needs"})
ATTITUDES = frozenset({"hoping", "hope", "think", "guess", "know", "believe", "wonder",
                       "wondering", "feel", "suppose", "reckon", "figure", "mean", "see"})
PLACE_WORDS = frozenset({"on", "in", "at", "near", "by", "of", "with", "from"})
PASSING = frozenset({"past", "pass", "by", "through", "cross", "over"})
STAY_WORDS = frozenset({"stay", "stays", "remain", "remains", "keep", "keeps", "hold", "holds"})
STILL_PLACES = frozenset({"put", "parked", "ground", "landed", "where", "place", "still", "there",
                          "position", "back"})


def is_stay(words: list[str]) -> bool:
    """Whether a piece keeps a robot where it is, for no time ("drone stays put", "keep the car
    parked", "the drone stays on the ground"): no step for it while the others act."""
    w = set(_words(words))
    return bool(w & STAY_WORDS) and bool(w & STILL_PLACES)


def robot_state(words: list[str], robot_words: frozenset[str]) -> bool:
    """Whether a piece describes what a robot is doing ("the drone is marking the spot")."""
    w = _words(words)
    k = 1 if w[:1] and w[0] in DETERMINERS else 0
    return len(w) > k + 2 and w[k] in robot_words and w[k + 1] in COPULAS and w[k + 2].endswith(
        "ing")


IMPERATIVES = frozenset({"let", "make", "have", "get", "keep", "do", "please", "go", "tell"})


def _words(tokens: list[str]) -> list[str]:
    return [t for t in tokens if t[:1].isalpha()]


def is_talk(tokens: list[str], label: str, lexicon: frozenset[str],
            robot_words: frozenset[str], named: bool) -> bool:
    """Whether a piece without values is a circumstance or a remark that asks for nothing
    (``label``: its class; ``lexicon``: the domain words; ``named``: it names a robot, and is
    then talk only as a remark with "is": "that is where the car is")."""
    words = _words(tokens)
    if not words:
        return False
    opens = tuple(words[:2]) in CIRCUMSTANCES or words[0] in REMARKS
    if not opens or named and not (words[0] in REMARKS and words[1:2] and words[1] in COPULAS
                                   and not set(words) & MODALS):
        return False  # "that is where the car is": talk; "... where the car has to go": not
    domain = set(words) & (lexicon - LEXICON_FUNCTION - robot_words)
    return not domain or (label in TASK_LABELS and not named)


def is_situation(words: list[str], lexicon: frozenset[str]) -> bool:
    """Whether a piece without values or robots only tells how things stand: "the arena is
    clear", "someone is walking near you", "film crew ready", "battery alarm", "the professor
    says", "I was hoping" -- a statement (a subject, then a copula, an auxiliary or a verb of
    saying or thinking) or a noun phrase that ends in a word of state. An imperative of a skill
    that no robot has ("wrap it up", "do a barrel roll") is neither, and stays unread."""
    w = _words(words)
    if w[:1] == ["let"] and w[-1] in PASSING:
        return True  # "let the marshal walk past": why the robot waits
    if not w or set(w) & (lexicon - LEXICON_FUNCTION - STATE_LEXICON - PLACE_WORDS) or (
            w[0] in IMPERATIVES):
        return False  # "keep it low": a manner asked for, not a state
    if w[-1] in STATE_WORDS or w[0] in ALARM_NOUNS:
        return True  # "surveyor here", "shift over", "battery warning on the drone"
    subject = 1 if w[0] in SUBJECTS else (2 if w[0] in DETERMINERS and len(w) > 2 else 0)
    if not subject and len(w) > 2 and w[1] in STATEMENT_VERBS and w[0] not in IMPERATIVES:
        subject = 1  # "range is hot", "victim reported", "professor says"
    if w[:1] in (["i"], ["we"]) and len(w) > 1 and w[1] in ATTITUDES | COPULAS:
        return True  # "I was hoping", "I know everyone's busy"
    return bool(subject) and any(v in STATEMENT_VERBS for v in w[subject:subject + 2])


def is_manner(tokens: list[str]) -> bool:
    """Whether a piece asks only for what every motion does: plan around obstacles."""
    words = set(_words(tokens))
    return bool(words & OBSTACLES) and bool(words & AVOID_WORDS) and words <= (
        AVOID_WORDS | OBSTACLES | {"the", "all", "any", "and", "of", "them", "please", "to", "be"})


def is_state(words: list[str], robot_words: frozenset[str]) -> bool:
    """Whether a piece only says where a robot is ("once the rover is in place")."""
    w = [t for t in _words(words) if t not in ("the", "our", "your", "it") and t not in robot_words]
    return bool(w) and w[0] in COPULAS and set(w[1:]) <= STATES and len(w) > 1


def is_report(tokens: list[str]) -> bool:
    """Whether a piece reports what is done ("the drone already found 5", "yesterday he told
    the drone to fly to (2, 2)") instead of asking."""
    words = set(tokens)
    if words & SIGHTINGS and any(t.startswith("<") for t in tokens) and not (
            words & (REQUEST_MODALS | MODALS)):
        return True  # "victim reported near marker 3", "last known position is (1, -5)"
    return bool(words & (REPORT_MARKERS | {"something", "anything"})) and bool(
        words & REPORT_VERBS) or bool(
        words & NARRATION_TIMES) or bool(words & NARRATORS and words & NARRATION_VERBS)


def is_question(sentence: list[str]) -> bool:
    """Whether a sentence (tokens up to its mark) asks about something rather than for it."""
    words = _words(sentence)
    if words[:1] in (["what"], ["why"], ["which"], ["who"], ["whose"]) and (
            words[1:2] in (["is"], ["are"], ["was"], ["does"], ["did"])) and (
            "please" not in words) and not (set(words) & REQUEST_MODALS):
        return True  # "whats your battery level" (no question mark from a recogniser)
    if not sentence or sentence[-1] != "?" or not words or words[0] not in QUESTION_WORDS:
        return False
    if any(tuple(words[:len(r)]) == r for r in REQUEST_OPENINGS) or "please" in words:
        return False
    # "when you get a chance, could the drone fly to (0, 8)?": a request after a circumstance
    return not any(tok == "," and nxt in REQUEST_MODALS
                   for tok, nxt in zip(sentence, sentence[1:], strict=False))


def is_purpose(sentence: list[str]) -> bool:
    """Whether a sentence states the mission's purpose ("Mission: inspect the north-east
    corner.", "We need to verify landmark 4.", "Let's check sign 5.") rather than a step."""
    words = _words(sentence)
    if words[:1] == ["purpose"] and sentence[1:2] == [":"]:
        return True  # a heading such as "Mission:" / "Our job today:" (the normaliser's mark)
    for opening in PURPOSE_OPENINGS:
        n = len(opening)
        if tuple(words[:n]) == opening and words[n:n + 1] and words[n] in PURPOSE_VERBS:
            return True
    return False


def sentence_chunks(tokens: list[str]) -> list[tuple[list[str], str]]:
    """``tokens`` cut into runs of sentences of one kind: "order", "question" or "purpose"."""
    chunks: list[tuple[list[str], str]] = []
    start = 0
    for i, tok in enumerate(tokens):
        if tok in SENTENCE_MARKS or i == len(tokens) - 1:
            sentence = tokens[start:i + 1]
            kind = "question" if is_question(sentence) else (
                "purpose" if is_purpose(sentence) else "order")
            if chunks and chunks[-1][1] == kind:
                chunks[-1][0].extend(sentence)
            else:
                chunks.append((list(sentence), kind))
            start = i + 1
    return chunks


def is_small_talk(words: list[str], ignorable: frozenset[str]) -> bool:
    """Whether a piece's words beyond ``ignorable`` ones (fillers) are all small talk."""
    rest = [w for w in _words(words) if w not in ignorable]
    return bool(rest) and set(rest) <= SMALL_TALK


def takes_back(tokens: list[str]) -> bool:
    """Whether a piece takes back what the command asks ("never mind", "let's not do that")."""
    words = _words(tokens)
    if words[-2:] != ["never", "mind"]:  # "never mind the weather, search ...": a remark
        words = [w for w in words if w != "mind"]
    pairs = set(zip(words, words[1:], strict=False))
    do_not_do = any(words[i:i + 3] == ["do", "not", "do"] for i in range(len(words)))
    return bool(pairs & TAKE_BACK_PAIRS or set(words) & TAKE_BACK_WORDS or do_not_do)


HYPOTHETICALS = frozenset({"imagine", "imagining", "suppose", "supposing", "hypothetically",
                           "hypothetical", "theoretically", "theory"})


def is_hypothetical(tokens: list[str]) -> bool:
    """Whether a piece only supposes ("imagine the drone had taken off", "what if the car went
    to 3, 3", "would it have seen 2"): nothing is asked to be done."""
    words = _words(tokens)
    pairs = set(zip(words, words[1:], strict=False))
    past = any(a in ("would", "could", "might") and b == "have" and (
        c.endswith(("ed", "en", "wn")) or c in ("seen", "done", "gone", "found", "hit", "got"))
        for a, b, c in zip(words, words[1:], words[2:], strict=False))  # "would have seen"
    return bool(set(words) & HYPOTHETICALS or pairs & {("what", "if"), ("had", "been")} or past)


def is_correction(tokens: list[str]) -> bool:
    """Whether a piece only says that what came before was wrong ("no", "correction:", "no
    wait", "I mean")."""
    return tuple(_words(tokens)) in CORRECTIONS


def is_group_call(tokens: list[str]) -> bool:
    """Whether a piece only calls every robot ("both of you move!")."""
    words = _words(tokens)
    return bool(set(words) & GROUP_WORDS) and set(words) <= GROUP_CALL
