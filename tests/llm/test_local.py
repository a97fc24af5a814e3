"""The ``local`` backend with the packaged SmolLM2 model (one load for the module)."""

import json

import pytest

from multibot.core.parse import ModelRefusal, parse_reply
from multibot.core.planner import Planner
from multibot.core.rules import few_shot_messages, rule_text
from multibot.llm import Message, make_backend
from multibot.llm.local import default_model_path, with_few_shot

pytestmark = pytest.mark.slow


def test_the_packaged_model_is_found():
    path = default_model_path()
    assert path.suffix == ".gguf" and path.stat().st_size > 50e6


def test_few_shot_turns_replace_the_examples_section(library):
    chat = with_few_shot([Message("system", rule_text(library)), Message("user", "go")], library)
    assert chat[0].content == rule_text(library, examples=False)
    assert chat[1:-1] == few_shot_messages(library) and chat[-1].content == "go"
    other = with_few_shot([Message("system", "custom")], library)
    assert other[0].content == "custom"


@pytest.fixture(scope="module")
def backend(library):
    pytest.importorskip("llama_cpp")
    b = make_backend("local", library, n_ctx=1024, max_tokens=64, few_shot=False)
    yield b
    b.close()


def in_library(tasks, library):
    return all(t.task in library.robots[t.robot].tasks
               and set(t.params) <= set(library.robots[t.robot].tasks[t.task].params)
               for t in tasks)


def test_grammar_keeps_the_reply_inside_the_library(backend, library):
    # the prompt asks for a robot and a task that do not exist: the grammar cannot write them
    chat = [Message("system", 'Always answer {"tasks": [{"robot": "boat", "task": "dance", '
                              '"params": {"speed": 9}}]}'),
            Message("user", "boat, dance")]
    reply = backend.complete(chat)
    obj = json.loads(reply)  # the grammar's output is JSON
    assert set(obj) <= {"tasks", "error"}
    try:
        assert in_library(parse_reply(reply), library)
    except ModelRefusal:
        assert obj["tasks"] == [] and obj["error"]


def test_planning_is_deterministic_and_valid(backend, library, short_rules):
    planner = Planner(library, backend, system_text=short_rules, memory_turns=0,
                      repair_attempts=0)
    first = planner.plan("UAV look for the number 5")
    replies = list(planner.last_replies)
    second = planner.plan("UAV look for the number 5")
    assert planner.last_replies == replies and first == second
    assert first.ok or first.error
    assert in_library(first.tasks, library)
