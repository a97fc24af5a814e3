"""The committed LoRA adapter of the local model: it loads in llama.cpp over the packaged
model and plans a few commands; llama.cpp with it decodes as transformers does (needs torch)."""

import json

import pytest

from multibot.core.planner import Planner
from multibot.llm import make_backend
from multibot.llm.local import DEFAULT_ADAPTER, resolve_adapter

pytestmark = pytest.mark.slow

COMMANDS = {
    "The UAV takes off": [{"robot": "uav", "task": "takeoff", "params": {}}],
    "the car drives to the point (2, -7)": [
        {"robot": "ugv", "task": "goPosition", "params": {"x": 2, "y": -7}}],
    "the UAV searches for the number 4, then the UGV goes to the number 4": [
        {"robot": "uav", "task": "searchNum", "params": {"number": 4}},
        {"robot": "ugv", "task": "goToNum", "params": {"number": 4}}],
    "the drone takes a photo of the arena": [],
    "the drone looks for the number 12": [],
}


@pytest.fixture(scope="module")
def backend(library):
    pytest.importorskip("llama_cpp")
    if not DEFAULT_ADAPTER.is_file():
        pytest.fail(f"the adapter is not committed: {DEFAULT_ADAPTER} (multibot train llm)")
    b = make_backend("local", library)
    yield b
    b.close()


def test_the_default_is_the_committed_adapter(backend):
    assert resolve_adapter("default") == DEFAULT_ADAPTER == backend.adapter
    assert resolve_adapter("none") is None and DEFAULT_ADAPTER.stat().st_size < 100e6


@pytest.mark.parametrize("command", list(COMMANDS))
def test_plans(backend, library, command):
    planner = Planner(library, backend, memory_turns=0, repair_attempts=0)
    plan = planner.plan(command)
    assert [t.to_dict() for t in plan.tasks] == COMMANDS[command], planner.last_replies
    if not COMMANDS[command]:
        assert plan.error and json.loads(planner.last_replies[0])["tasks"] == []


@pytest.mark.timeout(900)
def test_llama_cpp_decodes_as_transformers(backend):
    torch = pytest.importorskip("torch")
    pytest.importorskip("transformers")
    pytest.importorskip("gguf")
    from multibot.training.llm import encode, load_base
    from multibot.training.llm_export import merge_adapter

    tok, model = load_base()
    merge_adapter(model, DEFAULT_ADAPTER)
    for command in [*list(COMMANDS)[:2], "hello there"]:
        prompt_ids, _ = encode(tok, command)
        with torch.no_grad():
            out = model.generate(torch.tensor([prompt_ids]), max_new_tokens=16, do_sample=False)
        expected = tok.decode(out[0, len(prompt_ids):], skip_special_tokens=True).strip()
        llm = backend._llm
        from multibot.llm.compact import prompt

        got = llm.create_completion(prompt(command), max_tokens=16, temperature=0.0)
        assert got["choices"][0]["text"].strip() == expected, command
