"""Preprocessing of the model's reply (paper Algorithm 1, Equation 2: ProMission = Preprocessing(
OriMission)).

The paper removes extra spaces, tabs and line breaks and replaces Chinese punctuation with its
English counterpart. Here, in order:

1. Unicode NFKC (full-width letters, digits and punctuation become ASCII: ``｛`` -> ``{``),
   then a table for the CJK and typographic marks NFKC leaves alone (``。、“”‘’【】「」`` ...),
   and zero-width characters removed;
2. a Markdown code fence, if any, is replaced by its content (the first fence that holds a
   bracket), so ```` ```json {...} ``` ```` and a fence with prose around it both work;
3. prose before the first ``{`` / ``[`` and after the last ``}`` / ``]`` is cut off;
4. whitespace runs (tabs, line breaks, non-breaking spaces) become one space.

Pure string functions: no JSON is decoded here (that is ``parse.py``, the task split).
"""

from __future__ import annotations

import re
import unicodedata

MAX_REPLY_CHARS = 20_000  # a longer reply is cut here before anything else looks at it

# Marks that NFKC keeps as they are, mapped to their ASCII counterparts.
_PUNCT = str.maketrans({
    "\u3002": ".", "\uff61": ".",  # 。 ｡ ideographic full stop
    "\u3001": ",", "\uff64": ",",  # 、 ､ ideographic comma
    "\u201c": '"', "\u201d": '"', "\u201e": '"', "\u201f": '"',  # “ ” „ ‟
    "\u2018": "'", "\u2019": "'", "\u201a": "'", "\u201b": "'",  # ‘ ’ ‚ ‛
    "\u300c": '"', "\u300d": '"', "\u300e": '"', "\u300f": '"',  # 「 」 『 』
    "\u3010": "[", "\u3011": "]", "\u3014": "[", "\u3015": "]",  # 【 】 〔 〕
    "\u3016": "[", "\u3017": "]", "\u3008": "<", "\u3009": ">",  # 〖 〗 〈 〉
    "\u300a": "<", "\u300b": ">",  # 《 》
    "\u2212": "-", "\u2013": "-", "\u2014": "-", "\u2010": "-", "\u2011": "-",  # − – — ‐ ‑
    "\u00ab": '"', "\u00bb": '"',  # « »
    "\u200b": "", "\u200c": "", "\u200d": "", "\u2060": "", "\ufeff": "",  # zero-width
})

_FENCE = re.compile(r"```[ \t]*[A-Za-z0-9_+-]*[ \t]*\n?(.*?)(?:```|\Z)", re.DOTALL)
_SPACE = re.compile(r"\s+")


def normalize_punctuation(text: str) -> str:
    """Full-width and CJK punctuation to ASCII (NFKC plus a table)."""
    return unicodedata.normalize("NFKC", text).translate(_PUNCT)


def strip_code_fence(text: str) -> str:
    """The content of the first Markdown code fence that holds a bracket, else ``text``."""
    for match in _FENCE.finditer(text):
        body = match.group(1)
        if "{" in body or "[" in body:
            return body
    return text


def strip_prose(text: str) -> str:
    """Cut everything before the first opening bracket and after the last closing one."""
    starts = [i for i in (text.find("{"), text.find("[")) if i >= 0]
    if not starts:
        return text
    start = min(starts)
    end = max(text.rfind("}"), text.rfind("]"))
    return text[start:end + 1] if end > start else text[start:]


def collapse_whitespace(text: str) -> str:
    return _SPACE.sub(" ", text).strip()


def preprocess(reply: str) -> str:
    """ProMission: the reply, cleaned for the task split (Algorithm 1 and Equation 2)."""
    text = reply[:MAX_REPLY_CHARS]
    text = normalize_punctuation(text)
    text = strip_code_fence(text)
    text = strip_prose(text)
    return collapse_whitespace(text)
