"""``POST /api/voice`` over real HTTP: transcript back, spoken stop at once, caps and guards."""

import socket

import httpx
import numpy as np
import pytest

from multibot.ui.server import WebServer
from multibot.ui.voice_route import VOICE_BODY_MAX
from multibot.voice.audio import encode_wav
from tests.ui.conftest import reply
from tests.voice.speech import needs_tools, spoken

pytest.importorskip("pocketsphinx")


def _port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def served(make_session):
    servers = []

    def serve(session, token=None):
        web = WebServer(session, "127.0.0.1", _port(), token=token).start()
        servers.append(web)
        base = f"http://127.0.0.1:{web.port}"  # the dashboard's own page sends its Origin
        return httpx.Client(base_url=base, headers={"Origin": base}, timeout=60)

    yield serve
    for web in servers:
        web.stop()


@pytest.fixture(scope="module")
def wavs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("route-speech")
    return lambda text: spoken(folder, text).read_bytes()


@needs_tools
def test_the_transcript_comes_back_and_nothing_moves_yet(make_session, served, wavs):
    session = make_session([reply(("uav", "takeoff", {}))])
    client = served(session)
    res = client.post("/api/voice", content=wavs("drone take off"),
                      headers={"Content-Type": "audio/wav"})
    assert res.status_code == 200, res.text
    data = res.json()
    assert data["status"] == "heard" and "off" in data["transcript"]
    assert data["override"] is None and 0.0 < data["confidence"] <= 1.0
    assert session.backend.calls == [] and not session.busy  # the operator accepts it first


@needs_tools
def test_a_spoken_stop_halts_the_running_plan_without_the_model(make_session, served, wavs,
                                                                 gate):
    def slow(messages):
        gate.wait(10)
        return reply(("uav", "takeoff", {}))

    session = make_session(respond=slow)
    client = served(session)
    assert client.post("/api/command", json={"text": "UAV take off"}).status_code == 202
    res = client.post("/api/voice", content=wavs("stop"))
    assert res.json()["status"] == "stopped" and res.json()["override"] == "stop"
    log = [e["text"] for e in client.get("/api/log").json()["events"]]
    assert any(t.startswith("STOP (voice): robots ") for t in log)
    assert len(session.backend.calls) == 1  # the typed command only


def test_too_large_bad_and_guarded(make_session, served):
    session = make_session()
    client = served(session)
    big = encode_wav(np.zeros(VOICE_BODY_MAX // 2 + 16, dtype=np.int16), 16000)
    res = client.post("/api/voice", content=big)
    assert res.status_code == 413
    just = encode_wav(np.zeros(VOICE_BODY_MAX // 2 - 64, dtype=np.int16), 16000)
    assert client.post("/api/voice", content=just).status_code == 400  # over 30 s: read, refused
    res = client.post("/api/voice", content=b"this is not audio")
    assert res.status_code == 400 and "not a WAV" in res.json()["reason"]
    res = client.post("/api/voice", content=b"x", headers={"Origin": "http://evil.example"})
    assert res.status_code == 403
    token = "s3cret-token-0123456789"
    guarded = served(make_session(), token=token)
    assert guarded.post("/api/voice", content=b"x").status_code == 403
    ok = guarded.post("/api/voice", content=b"x", headers={"X-Multibot-Token": token})
    assert ok.status_code == 400
    assert session.backend.calls == []
