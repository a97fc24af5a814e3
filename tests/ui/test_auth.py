"""The token rule: loopback without a token (Host and Origin checked), elsewhere with one."""

import pytest
from fastapi import FastAPI, Request, WebSocket
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from multibot.ui.auth import (
    COOKIE,
    TokenError,
    TokenGuard,
    check_token,
    is_loopback,
    is_loopback_bind,
)

TOKEN = "s3cret-s3cret-s3cret"
ORIGIN = "http://127.0.0.1:8765"
WS = "ws://127.0.0.1:8765/ws"


def _app(token, **limits):
    app = FastAPI()

    @app.get("/r")
    def read():
        return {"ok": True}

    @app.post("/w")
    def write():
        return {"ok": True}

    @app.post("/echo")
    async def echo(request: Request):
        return {"bytes": len(await request.body())}

    @app.post("/big")
    async def big(request: Request):
        return {"bytes": len(await request.body())}

    @app.websocket("/ws")
    async def ws(sock: WebSocket):
        await sock.accept()
        await sock.send_json({"ok": True})
        await sock.close()

    return TokenGuard(app, token, **limits)


@pytest.mark.parametrize("host,expected", [("127.0.0.1", True), ("127.1.2.3", True),
                                           ("::1", True), ("[::1]", True), ("localhost", True),
                                           ("0.0.0.0", False), ("192.168.1.5", False),
                                           ("evil.example", False)])
def test_is_loopback(host, expected):
    assert is_loopback(host) is expected


def test_loopback_needs_no_token_but_a_loopback_host_and_origin():
    client = TestClient(_app(None), base_url="http://127.0.0.1:8765")
    assert client.get("/r").status_code == 200
    assert client.post("/w", headers={"Origin": "http://127.0.0.1:8765"}).status_code == 200
    # DNS rebinding: a foreign name resolving to 127.0.0.1
    assert client.get("/r", headers={"Host": "evil.example:8765"}).status_code == 403
    # a foreign page posting to the local dashboard
    refused = client.post("/w", headers={"Origin": "http://evil.example"})
    assert refused.status_code == 403 and "other sites" in refused.json()["reason"]


def test_off_loopback_every_request_carries_the_token():
    client = TestClient(_app(TOKEN), base_url="http://10.0.0.5:8765")
    assert client.get("/r").status_code == 403
    assert client.get("/r", headers={"X-Multibot-Token": "wrong"}).status_code == 403
    assert client.get("/r", headers={"X-Multibot-Token": TOKEN}).status_code == 200
    assert client.get("/r", headers={"Authorization": "Bearer " + TOKEN}).status_code == 200
    assert client.get("/r?token=" + TOKEN).status_code == 200
    assert client.post("/w?token=" + TOKEN).status_code == 200


def test_a_cookie_reads_but_cannot_write():
    client = TestClient(_app(TOKEN), base_url="http://10.0.0.5:8765")
    client.cookies.set(COOKIE, TOKEN)
    assert client.get("/r").status_code == 200
    assert client.post("/w").status_code == 403
    assert client.post("/w", headers={"X-Multibot-Token": TOKEN}).status_code == 200


def test_websocket_needs_the_token_too():
    client = TestClient(_app(TOKEN), base_url="http://10.0.0.5:8765")
    with pytest.raises(WebSocketDisconnect) as err, client.websocket_connect("/ws"):
        pass
    assert err.value.code == 1008
    with client.websocket_connect("/ws?token=" + TOKEN) as ws:
        assert ws.receive_json() == {"ok": True}


# ---------------------------------------------------------------- issue 13: what did not hold
@pytest.mark.parametrize("token", ["", "   ", "short", "x" * 15])
def test_an_empty_or_short_token_is_refused_at_start_up(token):
    with pytest.raises(TokenError):
        check_token(token, "127.0.0.2")
    with pytest.raises(TokenError):
        check_token(token, "127.0.0.1")
    with pytest.raises(TokenError):
        TokenGuard(FastAPI(), token)


@pytest.mark.parametrize("host", ["127.0.0.2", "0.0.0.0", "::", "10.0.0.5", "localhost"])
def test_off_a_loopback_bind_a_token_is_made_up(host):
    assert not is_loopback_bind(host)
    made = check_token(None, host)
    assert made is not None and len(made) >= 16
    assert check_token(TOKEN, host) == TOKEN


@pytest.mark.parametrize("host", ["127.0.0.1", "::1", "[::1]"])
def test_on_loopback_no_token_is_needed(host):
    assert is_loopback_bind(host)
    assert check_token(None, host) is None


def test_origin_null_and_missing_origin_cannot_write_or_open_the_websocket():
    client = TestClient(_app(None), base_url=ORIGIN)
    assert client.post("/w", headers={"Origin": ORIGIN}).status_code == 200
    for headers in ({"Origin": "null"}, {}):
        refused = client.post("/w", headers=headers)
        assert refused.status_code == 403, headers
        with pytest.raises(WebSocketDisconnect) as err, client.websocket_connect(
                WS, headers=headers):
            pass
        assert err.value.code == 1008
    with client.websocket_connect(WS, headers={"Origin": ORIGIN}) as ws:
        assert ws.receive_json() == {"ok": True}
    assert client.get("/r").status_code == 200  # a read (an <img>, the page) needs no Origin


def test_a_page_of_another_loopback_origin_is_refused():
    client = TestClient(_app(None), base_url=ORIGIN)
    for origin in ("http://127.0.0.1:9999", "http://localhost:8765", "https://127.0.0.1:8765",
                   "http://[::1]:8765", "file://", "chrome-extension://abc"):
        assert client.post("/w", headers={"Origin": origin}).status_code == 403, origin
        with pytest.raises(WebSocketDisconnect), client.websocket_connect(
                WS, headers={"Origin": origin}):
            pass


def test_with_a_token_the_cookie_websocket_needs_the_dashboard_origin():
    client = TestClient(_app(TOKEN), base_url="http://10.0.0.5:8765")
    client.cookies.set(COOKIE, TOKEN)
    for headers in ({"Origin": "null"}, {}, {"Origin": "http://evil.example"}):
        with pytest.raises(WebSocketDisconnect), client.websocket_connect(
                "ws://10.0.0.5:8765/ws", headers=headers):
            pass
    with client.websocket_connect("ws://10.0.0.5:8765/ws",
                                  headers={"Origin": "http://10.0.0.5:8765"}) as ws:
        assert ws.receive_json() == {"ok": True}
    assert client.post("/w", headers={"Origin": "null", "X-Multibot-Token": ""}).status_code \
        == 403  # an empty header is no token


@pytest.mark.parametrize("token", [None, TOKEN])
def test_every_response_forbids_framing(token):
    client = TestClient(_app(token), base_url="http://127.0.0.1:8765")
    for response in (client.get("/r?token=" + TOKEN), client.get("/nowhere"),
                     client.post("/w", headers={"Origin": "null"})):
        assert response.headers["x-frame-options"] == "DENY"
        assert "frame-ancestors 'none'" in response.headers["content-security-policy"]
        assert response.headers["x-content-type-options"] == "nosniff"


def test_a_body_over_64_kib_is_refused_with_413_and_not_echoed():
    client = TestClient(_app(None), base_url=ORIGIN, headers={"Origin": ORIGIN})
    assert client.post("/echo", content=b"x" * 65536).json() == {"bytes": 65536}
    huge = client.post("/echo", content=b"x" * 10_000_000)
    assert huge.status_code == 413 and len(huge.content) < 200

    def chunks():  # no Content-Length: counted as it comes
        for _ in range(40):
            yield b"y" * 4096

    streamed = client.post("/echo", content=chunks())
    assert streamed.status_code == 413


def test_a_route_may_take_a_larger_body():
    client = TestClient(_app(None, route_limits={"/big": 2 * 1024 * 1024}), base_url=ORIGIN,
                        headers={"Origin": ORIGIN})
    assert client.post("/big", content=b"x" * 2_000_000).json() == {"bytes": 2_000_000}
    assert client.post("/big", content=b"x" * 3_000_000).status_code == 413
    assert client.post("/echo", content=b"x" * 100_000).status_code == 413


@pytest.mark.parametrize("host", ["[::1", "127.0.0.1:99999", "\u00ff\u00fe", "a" * 5000, ""])
def test_a_broken_host_header_is_refused_not_a_crash(host):
    client = TestClient(_app(None), base_url=ORIGIN)
    response = client.get("/r", headers={"Host": host.encode("latin-1")})
    assert response.status_code in (400, 403)
