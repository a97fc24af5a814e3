"""Commands pasted from documents, as plain command text (deterministic).

Operators paste a plan from an e-mail, a test plan, a lab notebook, a checklist or a slide:
markdown marks (``**bold**``, `` `code` ``, ``## Mission``), bullets and checkboxes, table rows
(``uav | takeoff | 4 m``), greetings and signatures (``Hi team, ... Best, Anna``) and
bookkeeping numbers that are no parameters (``Test plan v2.3, run 14:``, ``Ticket MB-207``,
``2026-12-18``, ``p.12``). Each line becomes a sentence, the marks and the bookkeeping go, and
what is left is read like any other command. Text without any of these passes unchanged.
"""

from __future__ import annotations

import re

_MARKS = re.compile(r"\*\*|__|`|^#+\s*|^\s*(?:[-*•>]|\[[ xX]?\])\s+", re.M)
_BULLET = re.compile(r"\s+\|\s+(?![^()]*\))|\s*•\s*")  # not "(-4 | 3)", a point
# a line that only greets or signs: "Hi team,", "Thanks,", "Best, Anna", "— Priya", "Anna"
_GREETING = re.compile(r"^(?:(?:hi|hello|hey|dear|morning)\b[\w ]{0,20}|(?:many )?thanks\b.*|"
                       r"thank you\b.*|cheers\b.*|best(?: regards)?\b.*|(?:kind )?regards\b.*|"
                       r"ta\b.*|[—–-]+\s*[A-Z][a-z]+)[,.!]*$", re.I)
_NAME = re.compile(r"^[A-Z][a-z]+[.!]?$")  # a signature, only right after a sign-off line
_OPENING = re.compile(r"^(?i:hi|hello|hey|dear)\s+(?:[A-Z][a-z]+|(?i:team|all|everyone))"
                      r"\s*[,—–-]+\s*")
_SIGN_OFF = re.compile(r"[,.!]?\s*(?i:(?:many )?thanks|thank you|cheers|best|regards|ta)[!.,]*"
                       r"\s*(?:[—–-]+\s*)?[A-Z][a-z]+[.!]?\s*$|\s+[—–]\s*[A-Z][a-z]+[.!]?\s*$")
# bookkeeping: versions, dates, clock times, ticket and document numbers
_BOOKKEEPING = re.compile(
    r"\bv\d+(?:\.\d+)+\b|\b\d{4}-\d{2}-\d{2}\b|\b\d{1,2}/\d{1,2}/\d{2,4}\b|\b\d{1,2}/\d{1,2}\b(?=\s+(?i:lab|notebook|briefing|meeting|run|test))|"
    r"\b\d{1,2}:\d{2}\b|\b[A-Za-z]{2,}-\d+\b|\bp\.\s?\d+\b|"
    r"\b(?:run|trial|slide|page|rev|revision|version|ticket|sop|firmware|build|sprint)"
    r"\s*#?\s*\d+(?:\.\d+)*\b|\(?\btodo\b\)?", re.I)
_DEBRIS = re.compile(r"^(?:[\s,:;.–—]|-(?!\d))+|(?<=\w)\s+(?:(?:[,:;–—]|-(?!\d))\s*){2,}|"
                     r"\s+[,:;]\s*(?=[:.])")  # never the minus of a number
_ITEM_MARK = re.compile(r"(?:^|(?<=[\s]))(?<!,\s)(\d)([.)])\s+(?=[^\d\s])")  # "1. ", "2) "
_STRUCK = re.compile(r"~~.*?~~")  # struck through: not to be done
_NOT_TO_RUN = re.compile(r"\bdraft\b|\b(?:do not|don't|dont|not to be) (?:run|execute)\b|"
                         r"请勿执行|草稿", re.I)


def _open_parens(text: str) -> int:
    line = text.rsplit("\n", 1)[-1]
    return line.count("(") - line.count(")")


def marked_not_to_run(text: str) -> bool:
    """Whether a pasted plan says it must not be run ("DRAFT - do not run", 草稿，请勿执行)."""
    return bool(_NOT_TO_RUN.search(text))
_TABLE_HEAD = re.compile(r"^\s*robot\s*\|.*$|^[\s|:-]+$", re.I | re.M)


def plain_text(text: str) -> str:
    """``text`` with document marks, greetings and bookkeeping removed, lines as sentences."""
    markers = [m for m in _ITEM_MARK.finditer(text) if m.group(2) == "." or _open_parens(
        text[:m.start()]) <= 0]  # the ")" of "(3, 3)" is no marker
    if len(markers) >= 2 and [m.group(1) for m in markers] == [
            str(k) for k in range(1, len(markers) + 1)]:  # "1. take off 2. fly to (3, 3)"
        for m in reversed(markers):
            text = text[:m.start(1)] + ". " + text[m.end():]
    table = bool(_TABLE_HEAD.search(text)) and "\n" in text
    text = _TABLE_HEAD.sub("", _STRUCK.sub(" ", text)) if table else _STRUCK.sub(" ", text)
    lines: list[str] = []
    signed, multi = False, "\n" in text.strip()  # greeting lines only in a message of lines
    for line in text.splitlines():
        line = _MARKS.sub(" ", line).strip()
        if not line or multi and (_GREETING.match(line) or signed and _NAME.match(line)):
            signed = signed or bool(line and not line.lower().startswith(("hi", "hello", "hey",
                                                                            "dear", "morning")))
            continue
        row = [c.strip() for c in line.split("|")]
        cells = len(row) > 2 and (table or all(len(c.split()) <= 3 for c in row))
        lines.append(" ".join(c for c in row if c) if cells else line)  # "uav | takeoff | 4 m"
    text = "".join(line.rstrip(".") + (" " if line.endswith(":") else ". ")
                   for line in lines).rstrip(". ") if len(lines) > 1 else "".join(lines)
    text = _OPENING.sub("", _SIGN_OFF.sub("", text.strip()))
    text = _BOOKKEEPING.sub(" ", _BULLET.sub(". ", text))
    text = re.sub(r"\(\s*[,;]?\s*\)", " ", text)
    return _DEBRIS.sub(lambda m: " " if m.start() else "", text)
