"""What the parser refuses to read, before any class is guessed (deterministic).

"Nothing unasked moves": a command is refused with a reason, instead of being read in part, when

- it holds a token the system cannot read: a symbol outside the usual punctuation, a Han
  character the Chinese lexicon does not know, a stray letter, or a word that is neither a domain
  word nor an English word (the sentence encoder's WordPiece vocabulary, with common suffixes,
  the prefixes re-/un-/pre- and two-word compounds such as ``waypoint``);
- it names a robot, vehicle, animal or person that is not one of ours (``the submarine``,
  ``the robot dog``), or puts an unknown noun where a robot's name goes (``the zork flies``);
- a piece without a task still holds content words (anything beyond politeness, vocatives,
  fillers and values): the parser cannot say what it asks for, so it must not drop it.
"""

from __future__ import annotations

import re

from multibot.nlu.chinese import has_han

ALLOWED_MARKS = frozenset(",.;:!?()[]{}<>-'\"/&=|#@+*%")  # punctuation a command may hold
TWO_LETTER_WORDS = frozenset("""am an as at be by do go he hi if in is it me my no of ok on or
so to up us we oh ah uh yo ya""".split())
SINGLE_LETTERS = frozenset({"a", "i", "x", "y", "z", "m", "s", "&"})
SUFFIXES = ("'s", "s", "es", "ed", "d", "ing", "er", "ers", "ly", "ies", "ied")
PREFIXES = ("re", "un", "pre")

# Nouns for things that could be taken for a robot and are none of ours.
FOREIGN_AGENTS = frozenset("""
submarine submarines sub boat boats ship ships yacht kayak canoe ferry vessel dog dogs puppy
cat cats horse horses cow fish tank tanks train trains tram plane planes airplane
airplanes aeroplane jet jets helicopter helicopters chopper rocket rockets satellite balloon
blimp airship glider kite hovercraft spaceship spacecraft ufo missile torpedo bike bikes bicycle
motorcycle motorbike scooter skateboard bus buses lorry van taxi tractor forklift excavator
bulldozer crane humanoid android cyborg person people man woman human humans soldier pilot
arm manipulator turtle turtlebot snake spider insect mule mouse robotdog
quadruped quadrupeds biped bipeds hexapod legged
""".split())

# Adjectives an operator puts before a robot's name ("little car!!", "the brave drone")
ADJECTIVES = frozenset("""little small big tiny cute brave good old new red blue green yellow
white black grey gray nice clever smart poor silly""".split())
# Words that carry no task: politeness, vocatives, fillers, radio procedure words, adverbs of
# manner and time, function words. A piece without a task made only of these may be dropped.
FILLER_WORDS = frozenset("""
a an the this that these those it its itself you your yourself yourselves we our us i me my
he she they them their his her robot robots team unit units everyone everybody all both
please pls plz kindly thanks thank thx ty cheers hey hi hello hallo ok okay alright right
good great fine cool now then first next also too as well again just still already soon
quickly quick fast faster slowly slow carefully safely immediately asap straight directly
right away once when while if can could would will should shall may might
must need needs want wants like please do does did be is are am was were been being have has
had get gets go ahead on so and or but for to at of in with by from over out roger copy
wilco affirmative understood acknowledged confirm confirmed ready standby stand attention
listen come yes yeah yep sure possible able whenever anytime moment second now let lets
let's mission task job command order orders operator control tower base station
me done good work thing nope oh very much lot appreciated appreciate sir madam buddy friend
folks dear morning afternoon evening greetings grateful obliged delighted glad pleasure
execute acknowledge instruct instructs tell ask kind trouble test testing advance gently gentle
nicely smoothly softly class worries prize star contestant
""".split()) | ADJECTIVES


_LETTERS = "abcdefghijklmnopqrstuvwxyz"


def edits1(word: str) -> set[str]:
    """Every string one deletion, swap, replacement or insertion away (Norvig's speller)."""
    splits = [(word[:i], word[i:]) for i in range(len(word) + 1)]
    deletes = [a + b[1:] for a, b in splits if b]
    swaps = [a + b[1] + b[0] + b[2:] for a, b in splits if len(b) > 1]
    replaces = [a + c + b[1:] for a, b in splits if b for c in _LETTERS]
    inserts = [a + c + b for a, b in splits for c in _LETTERS]
    return set(deletes + swaps + replaces + inserts)


def known_word(word: str, lexicon: frozenset[str], english: frozenset[str]) -> bool:
    """Whether ``word`` (lower case, letters) is a domain word or reads as English: itself, a
    suffixed or prefixed form, a two-word compound, or (from 4 letters) one typo away."""
    if word in lexicon or word in english:
        return True
    if len(word) >= 4 and any(w in english or w in lexicon for w in edits1(word)):
        return True
    if len(word) == 3 and any(word[:i] + c + word[i:] in lexicon for i in range(4)
                              for c in _LETTERS):  # "hve" -> "have" (a word of commands)
        return True
    if word.endswith("ies") and word[:-3] + "y" in english:
        return True
    for suf in SUFFIXES:
        stem = word[:-len(suf)]
        if word.endswith(suf) and len(stem) >= 2 and (stem in english or stem in lexicon or
                                                      stem + "e" in english):
            return True
    for pre in PREFIXES:
        if word.startswith(pre) and known_word_simple(word[len(pre):], lexicon, english):
            return True
    return any(len(word[:k]) >= 3 and len(word[k:]) >= 3 and word[:k] in english
               and known_word_simple(word[k:], lexicon, english) for k in range(3, len(word) - 2))


def known_word_simple(word: str, lexicon: frozenset[str], english: frozenset[str]) -> bool:
    return word in lexicon or word in english or (
        word.endswith("s") and (word[:-1] in english or word[:-1] in lexicon))


NUMBER = re.compile(r"-?\d+(?:\.\d+)?")  # a numeral token


def unreadable(tokens: list[str], lexicon: frozenset[str], english: frozenset[str],
               special: frozenset[str] = frozenset()) -> str | None:
    """The first token of a normalised command the parser cannot read, else None."""
    for tok in tokens:
        if tok in special or NUMBER.fullmatch(tok):
            continue
        if has_han(tok):
            return tok
        if len(tok) == 1 and not tok.isalpha():
            if tok not in ALLOWED_MARKS:
                return tok
            continue
        if not re.fullmatch(r"[a-z]+(?:'[a-z]+)?", tok):
            return tok
        if len(tok) == 1:
            if tok not in SINGLE_LETTERS:
                return tok
            continue
        if len(tok) == 2 and tok not in TWO_LETTER_WORDS and tok not in lexicon:
            return tok  # "tn": a vocabulary entry, but not a word of a command
        if not known_word(tok.replace("'", ""), lexicon, english):
            return tok
    return None


# People are no robots of ours, but "person in the arena!" is a warning, not a robot addressed:
# a person counts as an agent only as the subject of an action or when called ("man, go to 3").
PEOPLE = frozenset({"person", "people", "man", "woman", "human", "humans", "soldier", "pilot"})
AGENT_VERBS = frozenset("""fly flies go goes drive drives walk walks move moves run runs take
takes land lands search searches find finds follow follows come comes head heads ,""".split())


def foreign_agent(tokens: list[str]) -> str | None:
    """A noun for a vehicle, animal or person that is not one of the robots, else None."""
    for i, tok in enumerate(tokens):
        if tok not in FOREIGN_AGENTS:
            continue
        if tok in PEOPLE and tokens[i + 1:i + 2] not in ([v] for v in AGENT_VERBS):
            sentence = next((tokens[i:j] for j in range(i, len(tokens)) if tokens[j] in ".!?;"),
                            tokens[i:])
            if not any(NUMBER.fullmatch(t) for t in sentence):  # "a person near 3, 3": refused
                continue
        return tok
    return None


def content_words(words: list[str], robot_words: frozenset[str]) -> list[str]:
    """The words of a piece that are neither fillers nor robot names nor values."""
    return [w for w in words if w.isalpha() and w not in FILLER_WORDS and w not in robot_words
            and not (w.startswith("<") and w.endswith(">"))]
