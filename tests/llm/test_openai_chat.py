"""The ``openai`` backend against local servers on 127.0.0.1: one that never answers, and a
small scripted HTTP server for the structured-output step-down and the retry policy."""

import json
import socket
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from multibot.core.planner import Planner
from multibot.domain.errors import LLMError, LLMTimeout
from multibot.llm import Message, make_backend

CHAT = [Message("system", "rules, in JSON"), Message("user", "UAV take off")]
TAKEOFF = '{"tasks": [{"robot": "uav", "task": "takeoff", "params": {}}]}'


@pytest.fixture()
def silent_server():
    """Accepts connections and never replies; counts them."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(8)
    sock.settimeout(0.1)
    accepted, held, stop = [], [], threading.Event()

    def loop():
        while not stop.is_set():
            try:
                conn, _ = sock.accept()
            except OSError:
                continue
            accepted.append(1)
            held.append(conn)

    thread = threading.Thread(target=loop, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{sock.getsockname()[1]}/v1", accepted
    stop.set()
    thread.join(2)
    for conn in held:
        conn.close()
    sock.close()


def test_timeout_is_retried_a_bounded_number_of_times(library, silent_server):
    url, accepted = silent_server
    backend = make_backend("openai", library, base_url=url, model="m", timeout=0.3, retries=1,
                           backoff=0.01)
    with pytest.raises(LLMTimeout, match="2 tries"):
        backend.complete(CHAT)
    assert backend.attempts == 2 and len(accepted) == 2
    plan = Planner(library, backend).plan("UAV take off")  # and the planner does not raise
    assert not plan.ok and "no reply within 0.3 s" in plan.error
    backend.close()


def test_unreachable_server(library):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # closed again: nothing listens there
    backend = make_backend("openai", library, base_url=f"http://127.0.0.1:{port}/v1",
                           retries=2, backoff=0.0, timeout=1)
    with pytest.raises(LLMError, match="3 tries"):
        backend.complete(CHAT)


class Scripted(BaseHTTPRequestHandler):
    """Answers chat completions from ``server.script``: a list of (status, body) or 'echo'."""

    def log_message(self, *args):
        pass

    def do_POST(self):  # noqa: N802 - http.server's name
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        self.server.requests.append(body)
        fmt = (body.get("response_format") or {}).get("type")
        if fmt in self.server.reject:
            status, payload = 422, {"error": {"message": f"response_format {fmt} unsupported"}}
        else:
            status, payload = self.server.script.pop(0)
        data = json.dumps(payload).encode()
        self.send_response(status)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)


def completion(text):
    return 200, {"id": "x", "object": "chat.completion", "created": 0, "model": "m",
                 "choices": [{"index": 0, "finish_reason": "stop",
                              "message": {"role": "assistant", "content": text}}]}


@pytest.fixture()
def http_server():
    server = ThreadingHTTPServer(("127.0.0.1", 0), Scripted)
    server.requests, server.script, server.reject = [], [], set()
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield server
    server.shutdown()
    server.server_close()


def backend_for(library, server, **kw):
    return make_backend("openai", library, base_url=f"http://127.0.0.1:{server.server_port}/v1",
                        model="m", backoff=0.0, **kw)


def test_structured_output_steps_down_and_remembers(library, http_server):
    http_server.reject = {"json_schema"}
    http_server.script = [completion(TAKEOFF), completion(TAKEOFF)]
    backend = backend_for(library, http_server)
    assert backend.complete(CHAT) == TAKEOFF
    assert backend.mode == "json_object" and backend.attempts == 1
    assert [r["response_format"]["type"] for r in http_server.requests] == [
        "json_schema", "json_object"]
    first = http_server.requests[0]
    assert first["messages"] == [{"role": "system", "content": "rules, in JSON"},
                                 {"role": "user", "content": "UAV take off"}]
    assert first["response_format"]["json_schema"]["schema"]["required"] == ["tasks"]
    backend.complete(CHAT)
    assert len(http_server.requests) == 3  # no second try of json_schema


def test_plain_text_fallback(library, http_server):
    http_server.reject = {"json_schema", "json_object"}
    http_server.script = [completion(TAKEOFF)]
    backend = backend_for(library, http_server)
    assert backend.complete(CHAT) == TAKEOFF and backend.mode == "text"
    assert "response_format" not in http_server.requests[-1]


def test_server_errors_are_retried_then_given_up(library, http_server):
    http_server.script = [(500, {"error": {"message": "busy"}}), completion(TAKEOFF)]
    backend = backend_for(library, http_server, retries=2, structured=False)
    assert backend.complete(CHAT) == TAKEOFF and backend.attempts == 2
    http_server.script = [(503, {"error": {"message": "busy"}})] * 3
    with pytest.raises(LLMError, match="after 3 tries"):
        backend.complete(CHAT)


def test_client_errors_are_not_retried(library, http_server):
    http_server.script = [(401, {"error": {"message": "bad key"}})]
    backend = backend_for(library, http_server, retries=3, structured=False)
    with pytest.raises(LLMError, match="refused"):
        backend.complete(CHAT)
    assert backend.attempts == 1


def test_an_empty_message_is_an_error(library, http_server):
    http_server.script = [completion(None)]
    with pytest.raises(LLMError, match="empty"):
        backend_for(library, http_server, retries=0).complete(CHAT)
