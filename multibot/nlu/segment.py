"""Clause segmentation of a masked command, in execution order (deterministic).

Strong boundaries split a command into steps: sentence marks (``. ; ? !``) and sequence words
(``then``, ``after that``, ``afterwards``, ``finally``, ``next``, ``later``). Subordinate clauses
are put in the order they happen: ``A after B`` / ``A once B`` / ``A when B`` -> B, A;
``Before B, A`` -> A, B; ``After B, A`` / ``Once B, A`` stay as written. Weak boundaries
(``and``, commas, dashes, colons) split steps into pieces; the parser merges pieces that carry
no action (a vocative ``drone,``, ``please``, an altitude ``at 5 m``) into their neighbours.
"""

from __future__ import annotations

STRONG_MARKS = frozenset({".", ";", "?", "!"})
SEQUENCE_WORDS = frozenset({"then", "afterwards", "afterward", "finally", "lastly", "later",
                            "subsequently", "next", "thereafter", "eventually"})
SEQUENCE_BIGRAMS = frozenset({("after", "that"), ("after", "this"), ("after", "which"),
                              ("and", "then"), ("and", "finally"), ("and", "next"),
                              ("followed", "by")})
AFTER_WORDS = frozenset({"after", "once", "when", "whenever"})  # B happens first
BEFORE_WORDS = frozenset({"before"})  # A happens first
WEAK_MARKS = frozenset({",", "and", "-", ":", "also", "plus", "&"})
DROP_WORDS = frozenset({"first", "firstly", "initially", "second", "secondly", "third",
                        "thirdly", "now", "immediately", "please", "step"})
_SOON = ("as", "soon", "as")


def _strip(tokens: list[str]) -> list[str]:
    """Drop leading / trailing boundary and filler tokens."""
    edge = WEAK_MARKS | STRONG_MARKS | DROP_WORDS | {"so", "but", "(", ")"}
    i, j = 0, len(tokens)
    while i < j and tokens[i] in edge:
        i += 1
    while j > i and tokens[j - 1] in edge:
        j -= 1
    return tokens[i:j]


def split_strong(tokens: list[str]) -> list[list[str]]:
    """Steps separated by sentence marks and sequence words."""
    steps: list[list[str]] = [[]]
    i = 0
    while i < len(tokens):
        tok = tokens[i]
        pair = (tok, tokens[i + 1]) if i + 1 < len(tokens) else None
        if pair in SEQUENCE_BIGRAMS:
            steps.append([])
            i += 2
            continue
        if tok in STRONG_MARKS or (tok in SEQUENCE_WORDS and not (
                tok == "next" and pair is not None and pair[1] == "to")):
            steps.append([])
            i += 1
            continue
        steps[-1].append(tok)
        i += 1
    return [s for s in (_strip(s) for s in steps) if s]


def _sub_word_at(tokens: list[str], i: int) -> tuple[str, int] | None:
    """("after" | "before", length) if a subordinating conjunction starts at ``i``."""
    if tuple(tokens[i:i + 3]) == _SOON:
        return "after", 3
    if tokens[i] in AFTER_WORDS:
        return "after", 1
    if tokens[i] in BEFORE_WORDS:
        return "before", 1
    return None


def _after_means_then(step: list[str], i: int) -> bool:
    """"lands and after flies home", "first A, after B", "A, after it comes back": "after" as
    an adverb (afterwards), the way it is said in other languages, not "after B happens"."""
    if step[i] != "after" or i == 0 or step[i + 1:i + 2] in (["that"], ["this"], ["which"]):
        return False
    if step[i - 1] == "and":
        return True
    if step[i - 1] != ",":
        return False
    verb = step[i + 2] if len(step) > i + 2 else ""
    return "first" in step[:i] or "firstly" in step[:i] or (
        step[i + 1] == "it" and verb.endswith("s") and verb not in ("has", "is", "was", "does"))


def _sub_end(rest: list[str]) -> int | None:
    """Where a subordinate clause that ends in a pronoun ends, if a new subject follows it
    without a comma ("once it has found it the car goes there")."""
    if "," in rest:
        return None
    for j in range(2, len(rest) - 2):
        if rest[j] in ("it", "that", "them", "there") and rest[j + 1] in ("the", "then"):
            return j + 1
    return None


def order_subordinates(step: list[str]) -> list[list[str]]:
    """A step with a subordinate clause as clauses in the order they are carried out."""
    for i in range(len(step)):
        found = _sub_word_at(step, i)
        if not found:
            continue
        if _after_means_then(step, i):
            return [p for p in (_strip(step[:i]), *order_subordinates(step[i + 1:])) if p]
        kind, length = found
        rest = step[i + length:]
        end = _sub_end(rest) if i > 0 and step[i - 1] in (",", "and") else None
        if end is not None:  # "the drone finds 5, once it has found it the car goes there"
            rest = [*rest[:end], ",", *rest[end:]]
        if i == 0 or (step[i - 1] in (",", "and", ";") and "," in rest):
            head = _strip(step[:i])
            if "," in rest:  # "once B, A"
                c = rest.index(",")
                sub, main = _strip(rest[:c]), _strip(rest[c + 1:])
            else:
                sub, main = _strip(rest), []
            parts = [sub, *order_subordinates(main)] if kind == "after" else [
                *order_subordinates(main), sub]
            parts = [p for p in parts if p]
            return ([head] if head else []) + parts
        main = _strip(step[:i])  # "A after B"
        sub = _strip(step[i + length:])
        sub_parts = order_subordinates(sub) if sub else []
        parts = [*sub_parts, main] if kind == "after" else [main, *sub_parts]
        return [p for p in parts if p]
    return [step]


GO_AND = frozenset({"go", "goes", "come", "comes", "try", "tries"})
ALSO_BEFORE = frozenset({"to", "at", "towards", "toward", "over", "under", "below", "there"})
GERUNDS = frozenset({"looking", "searching", "hunting", "scanning", "seeking", "to"})


def split_weak(clause: list[str]) -> list[list[str]]:
    """Pieces separated by ``and``, commas, dashes and colons (and ``take off looking for``)."""
    pieces: list[list[str]] = [[]]
    for i, tok in enumerate(clause):
        if tok == "and" and i > 0 and clause[i - 1] in GO_AND:  # "go and find 5": one action
            continue
        if tok == "also" and clause[i + 1:i + 2] and (clause[i + 1] in ALSO_BEFORE or
                                                      clause[i + 1].startswith("<")):
            continue  # "fly also to 4 4": inside one action, not between two
        if tok in WEAK_MARKS:
            pieces.append([])
        elif tok in GERUNDS and i > 0 and clause[i - 1] == "off" and (
                tok != "to" or clause[i + 1:i + 2] in (["search"], ["look"], ["find"])):
            pieces.append([tok] if tok != "to" else [])
        elif tok not in DROP_WORDS:
            pieces[-1].append(tok)
    return [p for p in (_strip(p) for p in pieces) if p]


def segment(tokens: list[str]) -> list[list[str]]:
    """Masked tokens -> pieces in execution order."""
    return [piece for step in split_strong(tokens) for clause in order_subordinates(step)
            for piece in split_weak(clause)]
