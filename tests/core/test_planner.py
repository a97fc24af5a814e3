import pytest

from multibot.core.config import load_config
from multibot.core.planner import MAX_COMMAND_CHARS, Planner, make_planner
from multibot.core.rules import REPAIR_PREFIX, rule_text
from multibot.domain.errors import ConfigError, LLMError, LLMTimeout
from multibot.domain.tasks import Task
from multibot.llm import make_backend

SEARCH3 = '{"tasks": [{"robot": "uav", "task": "searchNum", "params": {"number": 3}}]}'


def planner(library, *replies, **kw):
    return Planner(library, make_backend("scripted", library, replies=replies), **kw)


def test_a_good_reply_is_a_plan(library):
    p = planner(library, SEARCH3)
    plan = p.plan("  Drone，\t look for ３ ")
    assert plan.ok and plan.tasks == (Task("uav", "searchNum", {"number": 3}),)
    (chat,) = p.backend.calls
    assert chat[0].role == "system" and chat[0].content == rule_text(library)
    assert chat[-1].content == "Drone, look for 3"  # whitespace and full-width noise removed


def test_a_bad_reply_is_repaired_with_the_reason(library):
    p = planner(library, '{"tasks": [{"robot": "uav", "task": "serch", "params": {}}]}', SEARCH3)
    plan = p.plan("find 3")
    assert plan.ok and plan.tasks[0].params == {"number": 3}
    repair = p.backend.calls[1]
    assert repair[-2].role == "assistant" and repair[-1].content.startswith(REPAIR_PREFIX)
    assert "no task 'serch'" in repair[-1].content
    assert len(p.last_replies) == 2


@pytest.mark.parametrize("attempts", [0, 1, 2])
def test_repair_is_bounded_and_the_refusal_stands(library, attempts):
    p = planner(library, *["garbage"] * 5, repair_attempts=attempts)
    plan = p.plan("find 3")
    assert not plan.ok and not plan.tasks and "no task list" in plan.error
    assert len(p.backend.calls) == attempts + 1


def test_a_limit_is_not_repaired(library):
    # what the operator asked for: repairing it would be a guess that moves a robot
    p = planner(library, SEARCH3.replace("3", "12"), SEARCH3)
    plan = p.plan("look for the number 12")
    assert not plan.ok and "outside 1-9" in plan.error and len(p.backend.calls) == 1


def test_a_model_refusal_stands(library):
    p = planner(library, '{"tasks": [], "error": "the robots cannot sing"}', SEARCH3)
    plan = p.plan("sing")
    assert plan.error == "the robots cannot sing" and len(p.backend.calls) == 1


@pytest.mark.parametrize("failure", [LLMTimeout("no reply within 15 s"), LLMError("down"),
                                     RuntimeError("bug in a backend")])
def test_a_failing_backend_gives_a_refusal_not_an_exception(library, failure):
    plan = planner(library, failure).plan("UAV take off")
    assert not plan.ok and not plan.tasks and "language backend failed" in plan.error


def test_bad_commands(library):
    p = planner(library)
    assert p.plan("   ").error == "empty command"
    assert p.plan(None).error == "empty command"  # type: ignore[arg-type]
    assert "longer than" in p.plan("x" * (MAX_COMMAND_CHARS + 1)).error
    assert p.backend.calls == []


def test_memory_is_capped_and_reset(library):
    p = planner(library, *[SEARCH3] * 5, memory_turns=2)
    for cmd in ("a", "b", "c"):
        p.plan(cmd)
    chat = p.messages("d")
    assert [m.content for m in chat if m.role == "user"] == ["b", "c", "d"]
    assert chat[2].role == "assistant" and '"searchNum"' in chat[2].content
    p.reset()
    assert [m.role for m in p.messages("e")] == ["system", "user"]


def test_no_memory(library):
    p = planner(library, SEARCH3, SEARCH3, memory_turns=0)
    p.plan("a")
    p.plan("b")
    assert len(p.backend.calls[1]) == 2


def test_make_planner_uses_the_configuration(library, tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("backend: scripted\nplanner: {repair_attempts: 1, memory_turns: 0}\n"
                   "backends: {scripted: {replies: ['" + SEARCH3.replace("'", "''") + "']}}\n")
    p = make_planner(config=load_config(cfg, env={}))
    assert p.backend.name == "scripted" and p.repair_attempts == 1 and p.memory_turns == 0
    assert p.plan("find 3").ok
    p = make_planner(config=load_config(cfg, env={}), repair_attempts=0, memory_turns=3)
    assert (p.repair_attempts, p.memory_turns) == (0, 3)
    with pytest.raises(ConfigError, match="did you mean 'scripted'"):
        make_planner("scripted2", library, config=load_config(cfg, env={}))
