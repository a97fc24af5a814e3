"""Property tests of the default parser: nothing moves unless the command has words for it.

The oracle is defined here, independently of the parser: a plan with any task needs the text to
hold a word for an action (an English verb of the domain, a task code or a Chinese verb, from
the lists below, written for this test) and, for a plan that moves a robot, something that
names where or what (a robot noun, a number, a task code). Random text, random bytes and
commands mutated by deleting, replacing or shuffling words are planned; whatever comes back
must pass the oracle, and a refusal that quotes the command shows only numbers it holds.
"""

import json
import re
from importlib import resources
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from multibot.core.validate import validate_tasks
from multibot.domain.errors import RefusalError
from multibot.nlu.parser import SemanticParser

ACTION_WORDS = re.compile(
    r"take|launch|lift|airborne|up|fly|flies|flew|go|goes|went|gone|going|move|drive|head|"
    r"travel|navigat|proceed|reach|arriv|visit|reposition|relocat|search|find|found|look|locat|"
    r"scout|seek|hunt|land|touch|return|back|home|rtl|rtb|rth|hover|hold|wait|stay|pause|climb|ascend|"
    r"rise|get|send|bring|come|put|position|under|below|beneath|there|to|want|need|like|"
    r"place|park|sit|visit|flight|begin|start|way|make|survey|figure|where|spot|check|scan|"
    r"explor|identif|detect|discover|pinpoint|track|determin|trace|approach|catch|ride|roll|"
    r"rush|hurr|zoom|cruise|run|hunt|seek|sought|idl|loiter|"
    r"descen|起飞|升空|飞|去|前往|到|找|搜|寻|移动|开|降|落|着陆|返|回|悬停|等|停留",
    re.IGNORECASE)
NAMING = re.compile(r"\d|uav|ugv|drone|car|rover|copter|quad|robot|vehicle|aircraft|truck|"
                    r"flyer|buggy|cart|uas|unit|number|start|home|base|launch|takeoff|"
                    r"无人机|小车|车|零|一|二|两|三|四|五|六|七|八|九|十|起点|出发|take|land|"
                    r"hover|wait|hold|off|rtl|rtb|rth|here|there|it|airborne|launch|lift|fly|flies|climb|"
                    r"ascend|descen|search|find|look|locate|air|down|"
                    r"起飞|降|落|着陆|悬停|返航|升空|飞|天", re.IGNORECASE)


@pytest.fixture(scope="module")
def parser(library):
    return SemanticParser(library)


def plan(parser, library, text: str) -> list:
    try:
        return list(validate_tasks(parser.parse(text), library))
    except RefusalError:
        return []


def commands() -> list[str]:
    base = Path(str(resources.files("multibot") / "data" / "nlu"))
    out = []
    for name in ("dev", "heldout"):
        with (base / f"{name}.jsonl").open(encoding="utf-8") as f:
            out += [json.loads(line)["command"] for line in f if line.strip()]
    return out[::7]


COMMANDS = commands()
SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


def _near(word: str, pattern: re.Pattern) -> bool:
    """``word`` holds a listed word, or is one typo (swap, drop, double) away from one."""
    if pattern.search(word):
        return True
    if len(word) < 5:
        return False
    variants = {word[:i] + word[i + 1:] for i in range(len(word))}
    variants |= {word[:i] + word[i + 1] + word[i] + word[i + 2:] for i in range(len(word) - 1)}
    variants |= {word[:i] + c + word[i:] for i in range(len(word) + 1)
                 for c in "abcdefghijklmnopqrstuvwxyz"}
    return any(pattern.search(v) for v in variants)


def oracle_allows(text: str, tasks: list) -> bool:
    """Necessary words for a plan with tasks: an action word and a naming word (typos allowed)."""
    if not tasks:
        return True
    words = re.findall(r"[^\W\d_]+|\d", text.lower()) or [text]
    return any(_near(w, ACTION_WORDS) for w in words) and any(_near(w, NAMING) for w in words)


@SETTINGS
@given(st.text(max_size=40))
def test_random_text_never_moves_without_the_words_for_it(parser, library, text):
    assert oracle_allows(text, plan(parser, library, text))


@SETTINGS
@given(st.text(alphabet="bcdfghjklmnpqrstvwxzBCDFGHJKLMNPQRSTVWXZ0123456789 <>~|#@!?%^&*,.;:()",
               max_size=24))
def test_garbage_without_vowels_never_moves(parser, library, text):
    # "RTL": PX4's return-to-launch; "RTB" / "RTH": return to base / home, words of the domain
    assume(not any(code in text.lower() for code in ("rtl", "rtb", "rth")))
    assert plan(parser, library, text) == []


@SETTINGS
@given(st.binary(max_size=48))
def test_random_bytes_never_move(parser, library, data):
    text = data.decode("latin-1")
    assert oracle_allows(text, plan(parser, library, text))
    assert plan(parser, library, data.decode("utf-8", errors="replace")) == [] or \
        oracle_allows(data.decode("utf-8", errors="replace"), [1])


@SETTINGS
@given(st.sampled_from(COMMANDS), st.integers(0, 2), st.randoms(use_true_random=False))
def test_mutated_commands_pass_the_oracle(parser, library, command, how, rnd):
    words = command.split()
    if how == 0 and len(words) > 1:
        del words[rnd.randrange(len(words))]
    elif how == 1:
        words[rnd.randrange(len(words))] = "".join(rnd.choice("bcdfghjklmnpqrstvwxz")
                                                    for _ in range(5))
    else:
        rnd.shuffle(words)
    text = " ".join(words)
    assert oracle_allows(text, plan(parser, library, text))


@SETTINGS
@given(st.integers(-30, 30), st.integers(-30, 30),
       st.sampled_from(["and then does a flip", "and sings", "then paints it blue",
                        "and photographs the 8", "at 45 m"]))
def test_a_refusal_quotes_only_the_numbers_typed(parser, library, x, y, tail):
    command = f"the drone flies to ({x}, {y}) {tail}"
    try:
        parser.parse(command)
        return
    except RefusalError as exc:
        reason = exc.reason
    quoted = " ".join(re.findall(r"'([^']*)'", reason))
    typed = set(re.findall(r"\d+", command))
    assert set(re.findall(r"\d+", quoted)) <= typed, (command, reason)


@pytest.mark.parametrize("command", [
    "the submarine dives to 3, 3", "the robot dog walks to 1,1", "cY<p~|Z7",
    "drone3 flies to 2,2", "the zorblax flies to (2, 2)", "the UAV flies to 3,4 and then "
    "does something else", "z 7", "3 4", "潜水艇前往(3,3)", "无人机拍照"])
def test_unsafe_readings_are_refused(parser, library, command):
    assert plan(parser, library, command) == []
