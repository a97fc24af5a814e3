"""Control characters, bidi overrides and lone surrogates are escaped; text stays text."""

from hypothesis import given
from hypothesis import strategies as st

from multibot.domain.textsafe import escape_controls, is_safe


def test_the_dangerous_characters_are_escaped():
    assert escape_controls("a\u202eb") == "a\\u202eb"
    assert escape_controls("\x1b[31mred\x07") == "\\x1b[31mred\\x07"
    assert escape_controls("one\ntwo\rthree\tfour") == "one\\ntwo\\rthree\\tfour"
    assert escape_controls("\u2066\u2069\u200f\u061c\x85\u2028") == \
        "\\u2066\\u2069\\u200f\\u061c\\x85\\u2028"
    assert escape_controls("\ud800") == "\\ud800"


def test_ordinary_text_is_left_alone():
    for text in ("Fly to (3, -2.5) at 4 m/s", "Drohne über Zürich", "无人机起飞", "ℓ ± ° ²", ""):
        assert escape_controls(text) == text


@given(st.text())
def test_whatever_the_text_the_result_is_safe_and_idempotent(text):
    once = escape_controls(text)
    assert is_safe(once) and escape_controls(once) == once
    once.encode("utf-8")  # no lone surrogate left
