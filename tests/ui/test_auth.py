"""The token rule: loopback without a token (Host and Origin checked), elsewhere with one."""

import pytest
from fastapi import FastAPI, WebSocket
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from multibot.ui.auth import COOKIE, TokenGuard, is_loopback


def _app(token):
    app = FastAPI()

    @app.get("/r")
    def read():
        return {"ok": True}

    @app.post("/w")
    def write():
        return {"ok": True}

    @app.websocket("/ws")
    async def ws(sock: WebSocket):
        await sock.accept()
        await sock.send_json({"ok": True})
        await sock.close()

    return TokenGuard(app, token)


@pytest.mark.parametrize("host,expected", [("127.0.0.1", True), ("127.1.2.3", True),
                                           ("::1", True), ("[::1]", True), ("localhost", True),
                                           ("0.0.0.0", False), ("192.168.1.5", False),
                                           ("evil.example", False)])
def test_is_loopback(host, expected):
    assert is_loopback(host) is expected


def test_loopback_needs_no_token_but_a_loopback_host_and_origin():
    client = TestClient(_app(None), base_url="http://127.0.0.1:8765")
    assert client.get("/r").status_code == 200
    assert client.post("/w", headers={"Origin": "http://localhost:8765"}).status_code == 200
    # DNS rebinding: a foreign name resolving to 127.0.0.1
    assert client.get("/r", headers={"Host": "evil.example:8765"}).status_code == 403
    # a foreign page posting to the local dashboard
    refused = client.post("/w", headers={"Origin": "http://evil.example"})
    assert refused.status_code == 403 and "other sites" in refused.json()["reason"]


def test_off_loopback_every_request_carries_the_token():
    client = TestClient(_app("s3cret"), base_url="http://10.0.0.5:8765")
    assert client.get("/r").status_code == 403
    assert client.get("/r", headers={"X-Multibot-Token": "wrong"}).status_code == 403
    assert client.get("/r", headers={"X-Multibot-Token": "s3cret"}).status_code == 200
    assert client.get("/r", headers={"Authorization": "Bearer s3cret"}).status_code == 200
    assert client.get("/r?token=s3cret").status_code == 200
    assert client.post("/w?token=s3cret").status_code == 200


def test_a_cookie_reads_but_cannot_write():
    client = TestClient(_app("s3cret"), base_url="http://10.0.0.5:8765")
    client.cookies.set(COOKIE, "s3cret")
    assert client.get("/r").status_code == 200
    assert client.post("/w").status_code == 403
    assert client.post("/w", headers={"X-Multibot-Token": "s3cret"}).status_code == 200


def test_websocket_needs_the_token_too():
    client = TestClient(_app("s3cret"), base_url="http://10.0.0.5:8765")
    with pytest.raises(WebSocketDisconnect) as err, client.websocket_connect("/ws"):
        pass
    assert err.value.code == 1008
    with client.websocket_connect("/ws?token=s3cret") as ws:
        assert ws.receive_json() == {"ok": True}
