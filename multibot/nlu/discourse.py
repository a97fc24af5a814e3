"""What a command says besides its orders (deterministic rules on normalised tokens).

Operators wrap orders in talk: a circumstance or a remark that asks for nothing ("now that the
batteries have been swapped, ...", "... that's where the survivor is!"), a report of what is
done ("the drone already found number 5, so ..."), a call to everyone ("both of you, move!"),
and sometimes they take the order back ("..., but let's not do that for now", "never mind").
The parser drops the first three kinds as talk (a report still tells what "it" refers to) and
refuses the whole command for the last. Each rule is narrow on purpose: a piece that holds a
value or a robot's name is never talk, so nothing that could be an order is dropped by them.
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
# A report of what is done: one of these with a verb of the past or the present.
REPORT_MARKERS = frozenset({"already", "earlier", "previously"})
REPORT_VERBS = frozenset({"found", "has", "have", "had", "was", "were", "is", "are", "took",
                          "went", "reached", "landed", "located", "spotted", "did", "flew",
                          "drove", "got", "arrived", "saw", "knows", "searched"})
# Words that take back what was asked ("never mind", "scratch that", "let's not do that").
TAKE_BACK_PAIRS = frozenset({("never", "mind"), ("scratch", "that"), ("forget", "it"),
                             ("forget", "that"), ("forget", "about"), ("cancel", "that"),
                             ("cancel", "it"), ("let", "not"), ("lets", "not"), ("ignore", "that"),
                             ("disregard", "that"), ("actually", "no"), ("no", "wait"),
                             ("wait", "no"), ("second", "thought"), ("not", "anymore")})
TAKE_BACK_WORDS = frozenset({"cancel", "abort", "disregard", "nevermind"})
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
TASK_LABELS = frozenset({"NONE", "UNREAD", "UNKNOWN"})  # the labels of no task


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
    if not opens or named and not (words[0] in REMARKS and words[1:2] and words[1] in COPULAS):
        return False
    domain = set(words) & (lexicon - LEXICON_FUNCTION - robot_words)
    return not domain or (label in TASK_LABELS and not named)


def is_manner(tokens: list[str]) -> bool:
    """Whether a piece asks only for what every motion does: plan around obstacles."""
    words = set(_words(tokens))
    return bool(words & OBSTACLES) and bool(words & AVOID_WORDS) and words <= (
        AVOID_WORDS | OBSTACLES | {"the", "all", "any", "and", "of", "them", "please", "to", "be"})


def is_report(tokens: list[str]) -> bool:
    """Whether a piece reports what is done ("the drone already found 5") instead of asking."""
    words = set(tokens)
    return bool(words & REPORT_MARKERS) and bool(words & REPORT_VERBS)


def takes_back(tokens: list[str]) -> bool:
    """Whether a piece takes back what the command asks ("never mind", "let's not do that")."""
    words = _words(tokens)
    pairs = set(zip(words, words[1:], strict=False))
    do_not_do = any(words[i:i + 3] == ["do", "not", "do"] for i in range(len(words)))
    return bool(pairs & TAKE_BACK_PAIRS or set(words) & TAKE_BACK_WORDS or do_not_do)


def is_group_call(tokens: list[str]) -> bool:
    """Whether a piece only calls every robot ("both of you move!")."""
    words = _words(tokens)
    return bool(set(words) & GROUP_WORDS) and set(words) <= GROUP_CALL
