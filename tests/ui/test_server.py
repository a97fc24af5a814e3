"""The dashboard's REST and WebSocket API over a real session (only the model is scripted)."""

import json
import math
import time

import pytest
from fastapi.testclient import TestClient

from multibot.ui.server import create_app
from tests.ui.conftest import reply

BASE = "http://127.0.0.1:8765"


def _client(session, token=None, base=BASE):
    """A client that stands for the dashboard's own page (its Origin is the dashboard's)."""
    return TestClient(create_app(session, token=token, rate=20.0), base_url=base,
                      headers={"Origin": base})


def _wait_log(client, text, timeout=60.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        events = client.get("/api/log").json()["events"]
        if any(text in e["text"] for e in events):
            return events
        time.sleep(0.1)
    raise AssertionError(f"no log line with {text!r}: {[e['text'] for e in events]}")


def test_the_page_and_its_assets_are_served(make_session):
    client = _client(make_session())
    page = client.get("/")
    assert page.status_code == 200 and 'id="stop"' in page.text and 'id="map"' in page.text
    for asset in ("/static/app.js", "/static/style.css"):
        assert client.get(asset).status_code == 200
    assert client.get("/static/../session.py").status_code == 404


def test_world_and_state(make_session):
    session = make_session()
    client = _client(session)
    assert client.get("/api/world").json() == session.world.to_dict()
    state = client.get("/api/state").json()
    assert set(state["robots"]) == {"uav", "ugv"}
    assert state["mode"] == "multibotgpt" and state["busy"] is False
    start = session.world.start("ugv")
    assert state["robots"]["ugv"]["x"] == pytest.approx(start.x, abs=0.05)


def test_a_command_runs_through_the_pipeline_and_moves_the_uav(make_session):
    session = make_session([reply(("uav", "goToPoint", {"x": 2.0, "y": 1.0}))],
                           realtime_factor=8.0)
    client = _client(session)
    answer = client.post("/api/command", json={"text": "UAV flies to the point (2, 1)"})
    assert answer.status_code == 202 and answer.json()["status"] == "accepted"
    events = _wait_log(client, "Mission complete")
    texts = [e["text"] for e in events]
    assert "Obtained the task, executing." in texts
    assert any(t.startswith("Plan: 1. uav.goToPoint(x=2.0, y=1.0)") for t in texts)
    uav = client.get("/api/state").json()["robots"]["uav"]
    assert uav["x"] == pytest.approx(2.0, abs=0.5) and uav["y"] == pytest.approx(1.0, abs=0.5)
    assert uav["z"] > 1.0


@pytest.mark.parametrize("body", [{"text": ""}, {"text": "x" * 501}, {"text": "a", "extra": 1},
                                  {}])
def test_malformed_commands_are_rejected(make_session, body):
    session = make_session()
    assert _client(session).post("/api/command", json=body).status_code == 422
    assert session.backend.calls == []


def test_stop_is_immediate_and_logged(make_session):
    client = _client(make_session())
    assert client.post("/api/stop").json() == {"status": "stopped"}
    assert _wait_log(client, "STOP (web): robots braking", timeout=2)


def test_modes_and_manual_control(make_session):
    session = make_session()
    client = _client(session)
    refused = client.post("/api/manual", json={"robot": "ugv", "vx": 0.5})
    assert refused.status_code == 409 and "not under manual control" in refused.json()["reason"]
    assert client.post("/api/mode", json={"mode": "nonsense"}).status_code == 409
    assert client.post("/api/mode", json={"mode": "participant"}).json()["mode"] == "participant"
    ok = client.post("/api/manual", json={"robot": "ugv", "vx": 9.0, "wz": 0.0})
    assert ok.status_code == 200
    assert ok.json()["command"]["vx"] == session.library.robots["ugv"].limits.speed_max
    landed = client.post("/api/manual", json={"robot": "uav", "vx": 1.0})
    assert landed.status_code == 409 and "take off" in landed.json()["reason"]
    assert client.post("/api/manual", json={"robot": "uav", "action": "takeoff"}).status_code \
        == 200
    tank = client.post("/api/manual", json={"robot": "tank", "vx": 1})
    assert tank.status_code == 409 and "the robots are uav, ugv" in tank.json()["reason"]
    assert client.post("/api/manual", json={"robot": "", "vx": 1}).status_code == 422


def test_trial_timer_and_questionnaire_write_the_results_file(make_session, tmp_path):
    session = make_session()
    client = _client(session)
    started = client.post("/api/trial/start", json={"condition": "mix", "participant": "P3"})
    assert started.status_code == 200 and started.json()["trial"]["running"]
    assert session.mode == "mix"
    assert client.post("/api/trial/answer", json={"self_evaluation": 5,
                                                  "consumption": 5}).status_code == 409
    finished = client.post("/api/trial/finish", json={"success": True}).json()["trial"]
    assert finished["awaiting_answers"] and finished["completion_s"] >= 0
    bad = client.post("/api/trial/answer", json={"self_evaluation": 11, "consumption": 2})
    assert bad.status_code == 409 and "0 to 10" in bad.json()["reason"]
    saved = client.post("/api/trial/answer", json={"self_evaluation": 7, "consumption": 2})
    assert saved.status_code == 200
    records = client.get("/api/trials").json()["trials"]
    assert records[0]["condition"] == "mix" and records[0]["self_evaluation"] == 7
    assert (tmp_path / "trials.jsonl").exists()


def test_camera_and_grid_pictures(make_session):
    client = _client(make_session())
    cam = client.get("/api/camera.jpg")
    assert cam.status_code == 200 and cam.content[:2] == b"\xff\xd8"
    deadline = time.monotonic() + 10
    while (grid := client.get("/api/grid.png")).status_code == 204:
        assert time.monotonic() < deadline, "the occupancy grid never appeared"
        time.sleep(0.2)
    assert grid.content[:8] == b"\x89PNG\r\n\x1a\n"
    meta = client.get("/api/state").json()["grid"]
    assert meta["extent"][0] < 0 < meta["extent"][1] and meta["version"] >= 1
    assert client.get("/api/state").json()["grids"]["ugv"] == meta
    # any robot's camera by name (the UGV's looks ahead: another picture); a robot that is not
    # here is a refusal that names the robots, never an error
    front = client.get("/api/camera.jpg?robot=ugv")
    assert front.status_code == 200 and front.content[:2] == b"\xff\xd8"
    assert front.content != cam.content
    for path, why in (("/api/camera.jpg?robot=uav7", "no robot 'uav7'; the robots are uav, ugv"),
                      ("/api/grid.png?robot=uav", "no UGV 'uav'; the UGVs are ugv")):
        refused = client.get(path)
        assert refused.status_code == 409 and refused.json()["reason"] == why
    assert client.get("/api/camera.jpg?robot=" + "u" * 40).status_code == 422


def test_a_fleet_state_has_every_robots_camera_map_and_path(make_session):
    from multibot.sim.worldgen import generate_world

    session = make_session(world=generate_world(3, fleet={"uav": 2, "ugv": 2}))
    client = _client(session)
    state = client.get("/api/state").json()
    assert state["cameras"] == ["uav1", "uav2", "ugv1", "ugv2"]
    assert state["paths"] == {} and state["routes"] == {}
    deadline = time.monotonic() + 10
    while set(client.get("/api/state").json()["grids"]) != {"ugv1", "ugv2"}:
        assert time.monotonic() < deadline, "the UGVs' maps never appeared"
        time.sleep(0.2)
    one, two = (client.get(f"/api/grid.png?robot={n}").content for n in ("ugv1", "ugv2"))
    assert one[:4] == two[:4] == b"\x89PNG" and one != two


def _xy(client, robot):
    r = client.get("/api/state").json()["robots"][robot]
    return r["x"], r["y"]


def test_in_a_fleet_manual_control_drives_the_robot_named_and_refuses_unknown_ones(make_session):
    from multibot.sim.worldgen import generate_world

    session = make_session(world=generate_world(3, fleet={"uav": 2, "ugv": 2}))
    client = _client(session)
    manual = client.get("/api/state").json()["manual"]
    assert manual == {"allowed": [], "robots": {"uav": ["uav1", "uav2"], "ugv": ["ugv1", "ugv2"]}}
    client.post("/api/mode", json={"mode": "mix"})  # the UGVs by hand, the UAVs by MultiBotGPT
    assert client.post("/api/manual", json={"robot": "uav2", "action": "takeoff"}).status_code \
        == 409
    before = {n: _xy(client, n) for n in ("ugv1", "ugv2")}
    for name in ("ugv7", "uav", "ugv"):  # no such robot in this fleet: refused, nothing moves
        refused = client.post("/api/manual", json={"robot": name, "vx": 0.5})
        assert refused.status_code == 409 and "ugv1, ugv2" in refused.json()["reason"]
    ok = client.post("/api/manual", json={"robot": "ugv2", "vx": 9.0})
    assert ok.json()["command"]["vx"] == session.library.robots["ugv"].limits.speed_max  # limits
    deadline = time.monotonic() + 20
    while math.dist(_xy(client, "ugv2"), before["ugv2"]) < 0.3:
        client.post("/api/manual", json={"robot": "ugv2", "vx": 0.5})  # within the dead-man time
        assert time.monotonic() < deadline, "ugv2 never moved"
        time.sleep(0.2)
    assert math.dist(_xy(client, "ugv1"), before["ugv1"]) < 0.02
    assert client.post("/api/stop", json={}).status_code == 200  # STOP halts it too
    assert session.manual.latest["ugv2"].is_zero
    client.post("/api/mode", json={"mode": "participant"})
    assert client.post("/api/manual", json={"robot": "uav2", "action": "takeoff"}).status_code \
        == 200
    assert client.post("/api/manual", json={"robot": "ugv1", "action": "land"}).status_code == 409


def test_websocket_sends_the_world_then_live_state_with_new_log_lines(make_session):
    session = make_session()
    client = _client(session)
    with client.websocket_connect("ws://127.0.0.1:8765/ws") as ws:
        hello = ws.receive_json()
        assert hello["type"] == "hello" and hello["world"] == session.world.to_dict()
        session.events.append("info", "hello operator")
        for _ in range(50):
            message = ws.receive_json()
            assert message["type"] == "state" and "robots" in message
            if any(e["text"] == "hello operator" for e in message["events"]):
                break
        else:
            raise AssertionError("the new log line never came through the WebSocket")


def test_off_loopback_the_token_is_required_everywhere(make_session):
    tok = "a-token-of-twenty-chars"
    client = _client(make_session(), token=tok, base="http://192.168.0.9:8765")
    assert client.get("/api/state").status_code == 403
    assert client.post("/api/stop").status_code == 403
    assert client.get("/api/state", headers={"X-Multibot-Token": tok}).status_code == 200
    page = client.get("/?token=" + tok)
    assert page.status_code == 200 and page.cookies.get("multibot_token") == tok


# ---------------------------------------------------------------- issue 13: no input crashes it
def test_a_lone_surrogate_is_refused_not_a_500(make_session):
    client = _client(make_session())
    for body in ('{"text": "\\ud800"}', '{"text": "take off \\udfff"}', '{"mode": "\\ud800"}'):
        path = "/api/mode" if "mode" in body else "/api/command"
        response = client.post(path, content=body.encode(),
                               headers={"Content-Type": "application/json"})
        assert response.status_code == 422, (body, response.status_code)
    assert client.get("/api/health").status_code == 200


def test_a_10_mb_body_is_refused_and_not_echoed(make_session):
    client = _client(make_session())
    huge = client.post("/api/command", json={"text": "x" * 10_000_000})
    assert huge.status_code == 413 and len(huge.content) < 200
    long = client.post("/api/command", json={"text": "x" * 60_000})  # under the cap: 422
    assert long.status_code == 422 and len(long.content) < 2000


def test_the_dashboard_cannot_be_framed(make_session):
    client = _client(make_session())
    for path in ("/", "/static/app.js", "/api/state", "/api/camera.jpg"):
        response = client.get(path)
        assert response.headers["x-frame-options"] == "DENY", path
        assert "frame-ancestors 'none'" in response.headers["content-security-policy"]


def test_no_input_gives_a_500(make_session):
    """Random bodies, JSON or not, at every route that takes one, and random query values."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    session = make_session()
    client = _client(session)
    json_values = st.recursive(
        st.none() | st.booleans() | st.integers(-(10**30), 10**30) | st.floats()
        | st.text(max_size=20),
        lambda inner: st.lists(inner, max_size=3) | st.dictionaries(
            st.sampled_from(["text", "mode", "robot", "vx", "vy", "vz", "wz", "action",
                             "condition", "participant", "success", "reason",
                             "self_evaluation", "consumption", "x"]), inner, max_size=4),
        max_leaves=10)
    routes = ["/api/command", "/api/mode", "/api/manual", "/api/trial/start",
              "/api/trial/finish", "/api/trial/answer", "/api/stop"]

    @settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
    @given(route=st.sampled_from(routes),
           body=json_values.map(lambda v: json.dumps(v).encode())
           | st.binary(max_size=64)
           | st.sampled_from([b'{"text": "\\ud800"}', b'{"robot": "uav", "vx": 1e999}',
                              b'{"text": "' + b"\xff" * 10 + b'"}', b"\x00", b"[" * 5000]))
    def post(route, body):
        response = client.post(route, content=body, headers={"Content-Type": "application/json"})
        assert response.status_code < 500, (route, body[:80], response.text[:200])

    @settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
    @given(since=st.text(max_size=30), limit=st.text(max_size=30))
    def query(since, limit):
        response = client.get("/api/log", params={"since": since, "limit": limit})
        assert response.status_code < 500

    post()
    query()
    session.stop(source="test")
