"""Integration: llama-cpp-python's OpenAI-compatible server with the packaged model, driven by
the ``openai`` backend over real HTTP on 127.0.0.1 (one server for the module)."""

import json
import os
import socket
import subprocess
import sys
import time

import httpx
import pytest

from multibot.core.planner import Planner
from multibot.llm import make_backend
from multibot.llm.local import default_model_path

pytestmark = pytest.mark.slow


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server_url():
    pytest.importorskip("llama_cpp.server.app", reason="llama-cpp-python[server] is missing")
    port = free_port()
    env = {**os.environ, "OMP_WAIT_POLICY": "PASSIVE"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "llama_cpp.server", "--model", str(default_model_path()),
         "--host", "127.0.0.1", "--port", str(port), "--n_threads", "2", "--n_ctx", "1024"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    url = f"http://127.0.0.1:{port}/v1"
    try:
        deadline = time.monotonic() + 90
        while True:
            if proc.poll() is not None:
                pytest.fail(f"the llama server exited with {proc.returncode}")
            try:
                if httpx.get(f"{url}/models", timeout=1).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            if time.monotonic() > deadline:
                pytest.fail("the llama server did not start in 90 s")
            time.sleep(0.3)
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def test_openai_backend_over_http(library, server_url, short_rules):
    backend = make_backend("openai", library, base_url=server_url, model="smollm2",
                           timeout=60, retries=0, max_tokens=80)
    planner = Planner(library, backend, system_text=short_rules, repair_attempts=0,
                      memory_turns=0)
    plan = planner.plan("UAV take off")
    # the server has no json_schema mode (it answers 500 naming response_format): the
    # backend stepped down to json_object with the library's schema
    assert backend.mode == "json_object"
    (reply,) = planner.last_replies
    assert reply.lstrip().startswith("{")
    assert plan.ok or plan.error
    for task in plan.tasks:
        assert task.task in library.robots[task.robot].tasks
    if plan.ok:  # the schema's constraint held end to end
        json.loads(reply)
    backend.close()
