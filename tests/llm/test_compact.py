"""The compact plan format of the fine-tuned local model, and its grammar."""

import json

import pytest

from multibot.llm.compact import (
    REFUSAL,
    CompactError,
    compact_grammar,
    from_compact,
    prompt,
    to_compact,
    to_reply,
)

PLAN = [{"robot": "uav", "task": "goToPoint", "params": {"x": 3, "y": -4.5, "z": 6}},
        {"robot": "ugv", "task": "goToNum", "params": {"number": 5}},
        {"robot": "uav", "task": "takeoff", "params": {}}]


def test_round_trip(library):
    text = to_compact(PLAN, library)
    assert text == "uav goToPoint 3 -4.5 z=6; ugv goToNum 5; uav takeoff"
    assert [t.to_dict() for t in from_compact(text, library)] == PLAN
    assert json.loads(to_reply(text, library)) == {"tasks": PLAN}


def test_no_task_is_a_refusal(library):
    assert to_compact([], library) == REFUSAL
    reply = json.loads(to_reply(" none ", library))
    assert reply["tasks"] == [] and reply["error"]


@pytest.mark.parametrize("text", ["boat dance", "uav dance", "uav searchNum", "uav searchNum 3 4",
                                  "uav goToPoint 1 2 w=3", "uav searchNum x", "uav takeoff "
                                  "altitude=inf", "uav", "; ;"])
def test_unreadable_text_is_an_error(library, text):
    with pytest.raises(CompactError):
        from_compact(text, library)


def test_prompt_is_the_command_only(library):
    assert prompt("  the UAV\ntakes off ") == "Command: the UAV takes off\nPlan:"


def test_grammar_parses_and_narrows(library):
    llama_cpp = pytest.importorskip("llama_cpp")
    full = compact_grammar(library)
    narrow = compact_grammar(library, numbers=[4], robots=["ugv"])
    for text in (full, narrow):
        llama_cpp.LlamaGrammar.from_string(text, verbose=False)
    assert '"uav ' not in narrow and '"4"' in narrow and "goToNum" in narrow
    assert "goPosition" in narrow  # x = y = 4 is possible
    only_refusal = compact_grammar(library, numbers=[], robots=[])
    assert only_refusal.strip() == 'root ::= " " "none"'


def test_the_reader_writes_one_spelling(library):
    from multibot.llm.compact import CommandReader

    reader = CommandReader(library)
    assert reader.text("The quadcopter flies to (two, -3.5)") == "the uav flies to ( 2 , -3.5 )"
    zh = reader.text("无人机寻找数字3，然后小车前往数字6的位置")
    assert zh.startswith("uav ") and " ugv " in zh and reader.numbers(zh) == [3.0, 6.0]
    assert reader.robots(zh) == {"uav", "ugv"}
    # a robot index is not a number the plan must use
    assert reader.numbers(reader.text("drone3 flies to 2,2")) == [2.0, 2.0]


def test_a_plan_that_leaves_out_a_number_is_caught():
    from multibot.domain.tasks import Task
    from multibot.llm.compact import unused_numbers

    text = "the uav take off to 30 m , then search for number 4"
    assert unused_numbers(text, [Task("uav", "takeoff"), Task("uav", "searchNum", {"number": 4})]
                          ) == [30.0]
    assert unused_numbers(text, [Task("uav", "takeoff", {"altitude": 30}),
                                 Task("uav", "searchNum", {"number": 4})]) == []
    # a duration said in minutes is read in seconds, and used by them
    assert unused_numbers("uav hover for 120 seconds", [Task("uav", "hold", {"seconds": 120})]
                          ) == []


def test_a_grammar_for_longer_plans_has_no_refusal(library):
    g = compact_grammar(library, numbers=[3], min_tasks=2)
    assert '"none"' not in g and "{1,7}" in g
    assert '"none"' in compact_grammar(library, numbers=[3])


def test_a_step_written_twice_is_one():
    from multibot.domain.tasks import Task, without_repeats

    go = Task("uav", "goToPoint", {"x": 5, "y": 5})
    hold = Task("uav", "hold", {"seconds": 5})
    assert without_repeats([go, go]) == [go]
    assert without_repeats([go, hold, hold, go]) == [go, hold, hold, go]  # two waits: 10 s
    assert without_repeats([go, Task("uav", "goToPoint", {"x": 5, "y": 4})])[1].params["y"] == 4


@pytest.mark.parametrize(("command", "refused"), [
    ("the drone flies 3 m to the left", True),
    ("the submarine dives to 3, 3", True),
    ("drone, orbit the tower", True),
    ("the drone flies to 3, 3 and then it lands", False),
    ("the car drives to 2, 2", False),
    ("G2`#u!ymD-Vnx+$}|?K5pM/5x6iW^", True),
])
def test_word_level_refusals_before_the_model(library, command, refused):
    from multibot.llm.compact import CommandReader

    reader = CommandReader(library)
    assert (reader.refusal(command) is not None) == refused


def test_sequence_words_count_steps():
    from multibot.llm.compact import CommandReader

    assert CommandReader.least_steps("uav find number 8 then return to start") == 2
    assert CommandReader.least_steps("uav take off , then fly to ( 1 , 1 ) and then land") == 3
    assert CommandReader.least_steps("ugv drive next to the uav") == 1
    assert CommandReader.least_steps("uav lift off ; then head to ( -4 , 6 )") == 2


@pytest.mark.parametrize(("tokens", "expected"), [
    ("hover for 2 minutes", "hover for 120 seconds"),
    ("wait half a minute", "wait 30 seconds"),
    ("wait a minute , then 1.5 min", "wait 60 seconds , then 90 seconds"),
    ("hold for an hour", "hold for 3600 seconds"),
    ("fly to 2 , 3 at 4 m", "fly to 2 , 3 at 4 m"),  # metres stay
])
def test_durations_are_written_in_seconds(tokens, expected):
    from multibot.llm.compact import durations_in_seconds

    assert " ".join(durations_in_seconds(tokens.split())) == expected
