import json

from multibot.core.parse import ModelRefusal, parse_reply
from multibot.core.rules import (
    REPAIR_PREFIX,
    build_rules,
    example_pairs,
    few_shot_messages,
    operator_command,
    repair_message,
    rule_text,
)
from multibot.core.validate import validate_tasks
from multibot.domain.language import Message
from multibot.domain.tasks import Task


def test_rule_text_has_the_figure_4_sections_in_order(library):
    text = rule_text(library)
    marks = [library.system.description.strip()[:40], "Missions", "Parameters", "Examples",
             library.system.concluding.strip()[:40]]
    positions = [text.index(m) for m in marks]
    assert positions == sorted(positions)


def test_every_robot_task_and_parameter_is_described(library):
    text = rule_text(library)
    for rname, robot in library.robots.items():
        assert f"robot {rname!r}" in text
        for tname, task in robot.tasks.items():
            assert f"task {tname!r}" in text
            for pname in task.params:
                assert f"{pname} (" in text
    assert "-9.7 to 9.7" in text  # arena bounds less the margin


def test_examples_round_trip_through_parse_and_validate(library):
    pairs = example_pairs(library, refusals=False)
    assert len(pairs) == len(library.examples())
    for example, (command, reply) in zip(library.examples(), pairs, strict=True):
        assert command == example.command
        tasks = validate_tasks(parse_reply(reply), library)
        expected = [Task(t.robot, t.task, dict(t.params)) for t in example.tasks]
        assert [(t.robot, t.task, t.params) for t in tasks] == [
            (t.robot, t.task, t.params) for t in expected]


def test_refusal_examples_are_refusals(library):
    refusals = example_pairs(library)[len(library.examples()):]
    assert refusals
    for _, reply in refusals:
        assert json.loads(reply)["tasks"] == []
        try:
            parse_reply(reply)
        except ModelRefusal as exc:
            assert exc.reason == json.loads(reply)["error"]
        else:
            raise AssertionError("a refusal example parsed as a plan")


def test_rules_without_examples_drop_only_that_section(library):
    short = rule_text(library, examples=False)
    assert "Examples:" not in short and "Missions" in short and "\n\n\n" not in short
    assert build_rules(library).examples in rule_text(library)


def test_few_shot_turns_alternate(library):
    turns = few_shot_messages(library)
    assert [m.role for m in turns[:4]] == ["user", "assistant", "user", "assistant"]
    assert len(turns) == 2 * len(example_pairs(library))


def test_operator_command_skips_repair_turns():
    chat = [Message("system", "rules"), Message("user", "UAV take off"),
            Message("assistant", "junk"), repair_message("bad reply.")]
    assert chat[-1].content.startswith(REPAIR_PREFIX)
    assert "bad reply.." not in chat[-1].content  # the reason's full stop is not doubled
    assert operator_command(chat) == "UAV take off"
    assert operator_command([Message("system", "x")]) == ""
