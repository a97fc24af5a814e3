import pytest

from multibot.core.preprocess import (
    MAX_REPLY_CHARS,
    collapse_whitespace,
    normalize_punctuation,
    preprocess,
    strip_code_fence,
    strip_prose,
)


@pytest.mark.parametrize(("raw", "clean"), [
    ("｛“tasks”：［］｝", '{"tasks":[]}'),  # full-width braces, colon, brackets; curly quotes
    ("a，b。c、d", "a,b.c,d"),
    ("【1】「x」", '[1]"x"'),
    ("x \u2212 3 \u2013 4", "x - 3 - 4"),
    ("a\u200bb\ufeff", "ab"),
    ("１２３", "123"),
])
def test_punctuation_to_ascii(raw, clean):
    assert normalize_punctuation(raw) == clean


def test_code_fence_is_replaced_by_its_content():
    reply = 'Sure!\n```json\n{"tasks": []}\n```\nHope this helps.'
    assert strip_code_fence(reply).strip() == '{"tasks": []}'
    assert strip_code_fence("```\nno brackets here\n```") == "```\nno brackets here\n```"
    assert strip_code_fence('```json\n{"tasks": [').strip() == '{"tasks": ['  # unclosed fence


def test_prose_around_the_answer_is_cut():
    assert strip_prose('Here you go: {"a": 1} done.') == '{"a": 1}'
    assert strip_prose("no json at all") == "no json at all"


def test_whitespace_noise_collapses():
    assert collapse_whitespace(' {\t"a":\n\n 1 }\r\n') == '{ "a": 1 }'


def test_preprocess_chains_the_steps():
    reply = ('好的：\n```json\n｛"tasks"：［｛"robot"："uav"，"task"："takeoff"，'
             '"params"：｛｝｝］｝\n```')
    assert preprocess(reply) == '{"tasks":[{"robot":"uav","task":"takeoff","params":{}}]}'


def test_overlong_reply_is_cut():
    assert len(preprocess("x" * (MAX_REPLY_CHARS * 2))) == MAX_REPLY_CHARS
