"""Text safe to show: control characters and bidi overrides escaped.

A command, a model's reply or a world file may carry a raw ESC (terminal escape sequences), a
newline (a forged log line) or U+202E RIGHT-TO-LEFT OVERRIDE (text that reads otherwise than it
is). Every log and terminal line goes through :func:`escape_controls`, which writes such a
character as ``\\x1b``, ``\\n``, ``\\u202e``: visible, and the same on every screen.
"""

from __future__ import annotations

import re

# C0 and C1 controls, DEL; bidi marks, embeddings, overrides and isolates; line/paragraph
# separators; lone surrogates (not text at all)
_UNSAFE = re.compile("[\x00-\x1f\x7f-\x9f\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069"
                     "\u2028\u2029\ud800-\udfff]")
_NAMED = {"\n": "\\n", "\r": "\\r", "\t": "\\t"}


def _escape(match: re.Match[str]) -> str:
    ch = match.group()
    if ch in _NAMED:
        return _NAMED[ch]
    code = ord(ch)
    return f"\\x{code:02x}" if code < 0x100 else f"\\u{code:04x}"


def escape_controls(text: str) -> str:
    """``text`` with every control, bidi-formatting and surrogate character escaped."""
    return _UNSAFE.sub(_escape, text)


def is_safe(text: str) -> bool:
    return _UNSAFE.search(text) is None
