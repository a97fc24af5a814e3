"""End to end in a real headless browser (Debian's chromium, driven by Playwright).

The real session: simulator in real time (x6), the ``similarity`` language backend (offline),
dispatcher and robot layer. Type a command, watch the robots move on the map and the log report
success; press STOP and see them halt. Screenshots go to artifacts/.
"""

import json
import math

import pytest

from multibot.ui.server import WebServer
from multibot.ui.session import Session
from tests.ui.conftest import ARTIFACTS, free_port, log_has, needs_chromium, pose

pytestmark = needs_chromium


@pytest.fixture
def dashboard(tmp_path):
    session = Session(seed=2, realtime_factor=6.0, backend="similarity",
                      results_path=tmp_path / "trials.jsonl").start()
    web = WebServer(session, "127.0.0.1", free_port()).start()
    yield session, web
    web.stop()
    session.close()


def test_command_moves_the_robots_and_stop_halts_them(dashboard, browser_page):
    session, web = dashboard
    page = browser_page
    ARTIFACTS.mkdir(exist_ok=True)
    page.goto(web.url)
    page.wait_for_function("document.getElementById('conn').textContent === 'live'")
    page.wait_for_function("document.getElementById('row-uav').dataset.x !== undefined")
    map_before = page.evaluate("document.getElementById('map').toDataURL()")
    uav0 = pose(page, "uav")

    page.fill("#command", "UAV looking for where number 5 is.")  # paper, Table 1
    page.press("#command", "Enter")
    log_has(page, "Obtained the task, executing.")
    log_has(page, "Searching for target with coordinates (")
    log_has(page, "Mission complete")
    mark = session.world.landmark(5)
    uav = pose(page, "uav")
    assert math.dist(uav, (mark.x, mark.y)) < 1.0 and math.dist(uav, uav0) > 3.0
    found = page.evaluate("window.multibot.state.landmarks.find(l => l.number === 5)")
    assert math.dist((found["x"], found["y"]), (mark.x, mark.y)) < 0.5
    assert "5 at (" in page.locator("#found").inner_text()
    assert page.evaluate("window.multibot.trails.uav.length") > 5  # drawn on the map
    assert page.evaluate("document.getElementById('map').toDataURL()") != map_before
    page.wait_for_selector("#camera.live", timeout=10_000)  # the UAV camera view streams
    page.screenshot(path=str(ARTIFACTS / "dashboard-mission.png"), full_page=True)

    ugv0 = pose(page, "ugv")
    page.fill("#command", "The UGV arrives under the UAV")
    page.press("#command", "Enter")
    page.wait_for_function(
        "([x, y]) => { const r = document.getElementById('row-ugv').dataset;"
        " return Math.hypot(r.x - x, r.y - y) > 1.0; }", arg=list(ugv0), timeout=90_000)
    assert page.locator("#stop").is_visible()
    page.click("#stop")
    log_has(page, "STOP (web): robots braking", timeout=5_000)
    page.wait_for_timeout(1500)  # let it brake
    halted = pose(page, "ugv")
    page.wait_for_timeout(2000)  # 12 s of simulated time at x6
    assert math.dist(pose(page, "ugv"), halted) < 0.05
    ugv = session.runtime.backend.sim.snapshot()["robots"]["ugv"]
    assert ugv["v"] == pytest.approx(0.0, abs=1e-3)
    assert math.dist(halted, uav) > 1.0  # it never got there
    log_has(page, "Mission not completed", timeout=10_000)
    page.screenshot(path=str(ARTIFACTS / "dashboard-stopped.png"), full_page=True)
    assert page.errors == []


def test_manual_control_and_trial_questionnaire(dashboard, browser_page):
    session, web = dashboard
    page = browser_page
    page.set_viewport_size({"width": 390, "height": 844})  # a phone: STOP still in view
    page.goto(web.url)
    page.wait_for_function("document.getElementById('conn').textContent === 'live'")
    page.select_option("#mode", "participant")
    page.wait_for_function("!document.querySelector('.pad[data-robot=ugv]')"
                           ".classList.contains('disabled')")
    page.fill("#participant", "P1")
    page.click("#trial-start")
    page.wait_for_function("!document.getElementById('trial-done').disabled")
    ugv0 = pose(page, "ugv")
    page.locator("body").click(position={"x": 5, "y": 5})  # focus off the inputs
    page.keyboard.down("ArrowUp")
    page.wait_for_function(
        "([x, y]) => { const r = document.getElementById('row-ugv').dataset;"
        " return Math.hypot(r.x - x, r.y - y) > 0.3; }", arg=list(ugv0), timeout=30_000)
    page.keyboard.up("ArrowUp")
    box = page.locator("#stop").bounding_box()
    assert box is not None and box["y"] + box["height"] <= 844 and box["x"] >= 0
    page.click("#trial-done")
    page.wait_for_selector("#questionnaire[open]")
    page.fill("#q-perf", "9")
    page.fill("#q-cons", "3")
    page.screenshot(path=str(ARTIFACTS / "dashboard-questionnaire-mobile.png"))
    page.click("#q-submit")
    log_has(page, "scored: self-evaluation 9/10, consumption 3/10", timeout=10_000)
    record = session.trials.records()[0]
    assert record["condition"] == "participant" and record["participant"] == "P1"
    assert (record["self_evaluation"], record["consumption"]) == (9, 3)
    assert record["completion_s"] > 0
    assert page.errors == []


def test_with_a_token_the_page_works_and_without_it_nothing_does(tmp_path, browser_page):
    session = Session(seed=2, realtime_factor=2.0, planner=object(),
                      results_path=tmp_path / "trials.jsonl").start()
    web = WebServer(session, "127.0.0.1", free_port(), token="s3cret-token-0123").start()
    page = browser_page
    try:
        bare = web.url.split("?")[0]
        assert page.goto(bare).status == 403
        assert page.goto(web.url).status == 200
        page.wait_for_function("document.getElementById('conn').textContent === 'live'")
        page.goto(bare)  # the cookie from the first load carries the reads, JS the writes
        page.wait_for_function("document.getElementById('conn').textContent === 'live'")
        page.click("#stop")
        log_has(page, "STOP (web): robots braking", timeout=5_000)
        assert page.errors == []
    finally:
        web.stop()
        session.close()


def _fleet_plan(session):
    """uav1 searches for the digit farthest from it, both UGVs drive to points, all at once
    (``after: []``)."""
    number = _far_digit(session)
    return json.dumps({"tasks": [
        {"robot": "uav1", "task": "searchNum", "params": {"number": number}, "after": []},
        {"robot": "ugv1", "task": "goPosition", "params": {"x": 0.0, "y": -3.0}, "after": []},
        {"robot": "ugv2", "task": "goPosition", "params": {"x": 3.0, "y": 0.0}, "after": []},
    ]})


def _far_digit(session):
    start = session.world.start("uav1")
    return max(session.world.landmarks,
               key=lambda m: math.dist((m.x, m.y), (start.x, start.y))).number


SIGNATURE = """() => {  // the camera picture, 16 x 12 grey levels
  const img = document.getElementById('camera'), c = document.createElement('canvas');
  c.width = 16; c.height = 12;
  const g = c.getContext('2d'); g.drawImage(img, 0, 0, 16, 12);
  const d = g.getImageData(0, 0, 16, 12).data, out = [];
  for (let i = 0; i < d.length; i += 4) out.push((d[i] + d[i + 1] + d[i + 2]) / 3);
  return out;
}"""


def _show_camera(page, robot):
    page.select_option("#camera-robot", robot)
    page.wait_for_function("r => { const c = document.getElementById('camera');"
                           " return c.dataset.robot === r && c.complete && c.naturalWidth > 0; }",
                           arg=robot, timeout=20_000)
    return page.evaluate(SIGNATURE)


def test_a_fleet_dashboard_shows_every_robot_its_path_map_and_camera(make_session,
                                                                      browser_page):
    from multibot.sim.worldgen import generate_world

    world = generate_world(2, fleet={"uav": 2, "ugv": 2})
    session = make_session(respond=lambda _: _fleet_plan(session), seed=2,
                           realtime_factor=6.0, world=world)
    web = WebServer(session, "127.0.0.1", free_port()).start()
    names = ("uav1", "uav2", "ugv1", "ugv2")
    try:
        page = browser_page
        page.goto(web.url)
        page.wait_for_function("document.getElementById('conn').textContent === 'live'")
        page.wait_for_function("document.getElementById('row-ugv2')?.dataset.x !== undefined")
        for name in names:
            start = session.world.start(name)
            assert math.dist(pose(page, name), (start.x, start.y)) < 0.3
        assert page.locator("#row-uav").is_hidden() and page.locator("#row-ugv").is_hidden()
        page.wait_for_function("window.multibot.drawn && window.multibot.drawn.robots.length == 4")
        assert sorted(page.evaluate("window.multibot.drawn.labels")) == sorted(names)
        # every robot's camera is offered; the first UAV's is shown first
        assert page.locator("#camera-robot").is_visible()
        offered = page.eval_on_selector_all("#camera-robot option", "os => os.map(o => o.value)")
        assert offered == list(names)

        page.fill("#command", "everyone moves")
        page.press("#command", "Enter")
        log_has(page, "Searching for target", timeout=60_000)
        # every robot's row says the task it carries out now, all three at once
        page.wait_for_function(
            "() => ['uav1', 'ugv1', 'ugv2'].map(n => document.querySelector(`#row-${n} .st`)"
            ".textContent).join() === 'searchNum,goPosition,goPosition'", timeout=30_000)
        page.wait_for_function(
            "() => { const d = window.multibot.drawn;"
            " return d.paths.includes('ugv1') && d.paths.includes('ugv2')"
            " && d.routes.includes('uav1') && d.grids.includes('ugv1')"
            " && d.grids.includes('ugv2'); }", timeout=60_000)
        assert {"ugv1 goal", "ugv2 goal"} <= set(page.evaluate("window.multibot.drawn.labels"))
        # uav1 found its digit and hovers over it, uav2 stands on the ground: two pictures,
        # each with its own detections
        number = _far_digit(session)
        log_has(page, f"uav1.searchNum(number={number}): done", timeout=60_000)
        flying = _show_camera(page, "uav1")
        page.wait_for_function("n => document.getElementById('detections').textContent"
                               ".includes(n + ' (')", arg=str(number), timeout=20_000)
        grounded = _show_camera(page, "uav2")
        assert sum(abs(a - b) for a, b in zip(flying, grounded, strict=True)) / 192 > 5.0
        page.wait_for_function("window.multibot.state.detections_by.uav2 !== undefined")
        assert page.locator("#detections").inner_text() == "no detections"
        front = _show_camera(page, "ugv2")  # a UGV's front camera
        assert front != grounded
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "dashboard-fleet.png"), full_page=True)
        session.submit("stop uav2")
        log_has(page, "STOP uav2", timeout=10_000)
        assert page.errors == []
    finally:
        web.stop()


def test_in_a_fleet_the_pad_drives_the_robot_picked_and_stop_halts_it(make_session,
                                                                       browser_page):
    from multibot.sim.worldgen import generate_world

    session = make_session(seed=2, realtime_factor=6.0,
                           world=generate_world(2, fleet={"uav": 2, "ugv": 2}))
    web = WebServer(session, "127.0.0.1", free_port()).start()
    try:
        page = browser_page
        page.goto(web.url)
        page.wait_for_function("document.getElementById('conn').textContent === 'live'")
        page.wait_for_function("document.getElementById('row-ugv2')?.dataset.x !== undefined")
        page.select_option("#mode", "mix")
        page.wait_for_function("!document.querySelector('.pad[data-robot=ugv]')"
                               ".classList.contains('disabled')")
        pick = page.locator(".pad-robot[data-type=ugv]")
        assert pick.is_visible() and pick.input_value() == "ugv1"  # the first UGV by default
        page.select_option(".pad-robot[data-type=ugv]", "ugv2")
        one, two = pose(page, "ugv1"), pose(page, "ugv2")
        page.locator("body").click(position={"x": 5, "y": 5})  # focus off the inputs
        page.keyboard.down("ArrowUp")
        page.wait_for_function(
            "([x, y]) => { const r = document.getElementById('row-ugv2').dataset;"
            " return Math.hypot(r.x - x, r.y - y) > 0.3; }", arg=list(two), timeout=30_000)
        page.click("#stop")
        page.keyboard.up("ArrowUp")
        log_has(page, "STOP (web)", timeout=10_000)
        assert math.dist(pose(page, "ugv1"), one) < 0.02  # the other UGV never moved
        assert session.manual.latest["ugv2"].is_zero
        assert page.errors == []
    finally:
        web.stop()
