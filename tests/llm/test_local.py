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
    b = make_backend("local", library, adapter="none", n_ctx=1024, max_tokens=64,
                     few_shot=False)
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


def test_the_prefix_cache_carries_over_to_a_new_process(library, short_rules, tmp_path,
                                                          monkeypatch):
    pytest.importorskip("llama_cpp")
    monkeypatch.setenv("MULTIBOT_CACHE_DIR", str(tmp_path))
    chat = [Message("system", short_rules), Message("user", "UAV take off")]
    replies, restored = [], []
    for _ in range(2):  # two backends, as two processes would have
        b = make_backend("local", library, adapter="none", n_ctx=1024, max_tokens=48,
                         few_shot=False)
        replies.append(b.complete(chat))
        restored.append(b.restored_tokens)
        b.close()
    assert restored[0] == 0 and restored[1] > 20  # the second one read the first one's file
    assert replies[0] == replies[1]
    assert len(list(tmp_path.glob("local-*.kv"))) == 1


def test_a_corrupt_cache_file_is_ignored(library, short_rules, tmp_path, monkeypatch):
    pytest.importorskip("llama_cpp")
    monkeypatch.setenv("MULTIBOT_CACHE_DIR", str(tmp_path))
    b = make_backend("local", library, adapter="none", n_ctx=1024, max_tokens=48,
                         few_shot=False)
    chat = [Message("system", short_rules), Message("user", "UAV take off")]
    path = b._prefix_file(chat)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"not a llama state")
    reply = b.complete(chat)
    assert b.restored_tokens == 0 and reply.startswith("{")
    b.close()


def test_values_come_only_from_the_command(backend, library, short_rules):
    planner = Planner(library, backend, system_text=short_rules, memory_turns=0,
                      repair_attempts=0)
    plan = planner.plan("the car drives to the point 2, 7")
    values = {float(v) for t in plan.tasks for v in t.params.values()}
    assert values <= {2.0, 7.0}
    assert json.loads(planner.last_replies[0])  # still the grammar's JSON


def test_the_closing_prior(backend):
    llm = backend._llm
    bias = backend._logit_bias
    assert backend.close_bias > 0 and bias
    closing = llm.tokenize(b"]}", add_bos=False)
    going_on = llm.tokenize(b"},", add_bos=False)
    assert len(closing) == len(going_on) == 1  # single tokens in this vocabulary
    assert bias[closing[0]] > 0 > bias[going_on[0]]
    assert llm.tokenize(b" {", add_bos=False)[0] not in bias


def test_only_the_named_robot(backend, library, short_rules):
    planner = Planner(library, backend, system_text=short_rules, memory_turns=0,
                      repair_attempts=0)
    plan = planner.plan("the rover drives to the number 4")
    assert all(t.robot == "ugv" for t in plan.tasks)
    assert '"uav"' not in planner.last_replies[0]


def test_plan_jsonl_with_the_default_local_backend(tmp_path):
    """The real default path end to end: rule text, grammar, validation, one line per line."""
    import subprocess
    import sys

    pytest.importorskip("llama_cpp")
    cfg = tmp_path / "c.yaml"
    cfg.write_text("local: {max_tokens: 64}\n")
    proc = subprocess.run(
        [sys.executable, "-m", "multibot.cli", "plan", "--jsonl", "--backend", "local",
         "--config", str(cfg)],
        input="drone look for the number 12\n\n", capture_output=True, text=True, timeout=240,
        check=True)
    objs = [json.loads(line) for line in proc.stdout.splitlines()]
    assert len(objs) == 2 and objs[1] == {"tasks": [], "error": "empty command"}
    first = objs[0]
    # the grammar allows only the uav (named) and only the value 12 (said), which no uav
    # parameter accepts: a refusal, or a uav task without parameters (takeoff)
    assert (first["tasks"] == [] and first["error"]) or all(
        t["robot"] == "uav" and not t["params"] for t in first["tasks"])


class _Answers:
    """A stand-in for ``llama_cpp.Llama`` that answers every prompt with one compact text (the
    edge of the unit: what the backend does with a reply)."""

    def __init__(self, answer: str) -> None:
        self.answer = answer
        self.prompts: list[str] = []

    def create_completion(self, prompt, **kwargs):
        self.prompts.append(prompt)
        return {"choices": [{"text": " " + self.answer}]}

    def n_vocab(self) -> int:
        return 0


def test_a_reply_that_drops_a_number_is_refused(library):
    from multibot.core.planner import Planner
    from multibot.llm.local import DEFAULT_ADAPTER, LocalBackend

    if not DEFAULT_ADAPTER.is_file():
        pytest.skip("no adapter")
    fake = _Answers("uav takeoff; uav searchNum 4")
    backend = LocalBackend(library, llama=fake)
    plan = Planner(library, backend, memory_turns=0, repair_attempts=0).plan(
        "the quadcopter takes off to 30 m and then searches for the number four")
    assert not plan.tasks and "30" in plan.error
    # the model reads the normalised command, robots by their own names
    assert "uav" in fake.prompts[0] and "quadcopter" not in fake.prompts[0]
    assert "4" in fake.prompts[0]
    fake.answer = "uav takeoff altitude=3; uav searchNum 4"
    plan = Planner(library, backend, memory_turns=0, repair_attempts=0).plan(
        "the drone takes off to 3 m, then it looks for number 4")
    assert [t.task for t in plan.tasks] == ["takeoff", "searchNum"]


def test_a_step_dropped_at_the_end_is_asked_for_again(library):
    from multibot.core.planner import Planner
    from multibot.llm.local import DEFAULT_ADAPTER, LocalBackend

    if not DEFAULT_ADAPTER.is_file():
        pytest.skip("no adapter")

    class Shorter(_Answers):  # greedy stops a step early; asked for more, it gives the step
        def create_completion(self, prompt, **kwargs):
            self.prompts.append(prompt)
            text = "uav takeoff" if len(self.prompts) == 1 else "uav takeoff; uav goToPoint -2 4"
            return {"choices": [{"text": " " + text}]}

    fake = Shorter("")
    backend = LocalBackend(library, llama=fake)
    plan = Planner(library, backend, memory_turns=0, repair_attempts=0).plan(
        "take off, then fly to (-2, 4)")
    assert [t.task for t in plan.tasks] == ["takeoff", "goToPoint"] and len(fake.prompts) == 2
