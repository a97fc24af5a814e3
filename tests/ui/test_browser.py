"""End to end in a real headless browser (Debian's chromium, driven by Playwright).

The real session: simulator in real time (x6), the ``similarity`` language backend (offline),
dispatcher and robot layer. Type a command, watch the robots move on the map and the log report
success; press STOP and see them halt. Screenshots go to artifacts/.
"""

import math
import socket
import tempfile
from pathlib import Path

import pytest

from multibot.ui.server import WebServer
from multibot.ui.session import Session

CHROMIUM = Path("/usr/bin/chromium")
ARTIFACTS = Path(__file__).resolve().parents[2] / "artifacts"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]

pytestmark = [
    pytest.mark.browser,
    pytest.mark.skipif(not CHROMIUM.exists(), reason="Debian's chromium is missing at "
                       "/usr/bin/chromium: run scripts/install-browser.sh"),
]


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def dashboard(tmp_path):
    session = Session(seed=2, realtime_factor=6.0, backend="similarity",
                      results_path=tmp_path / "trials.jsonl").start()
    web = WebServer(session, "127.0.0.1", _free_port()).start()
    yield session, web
    web.stop()
    session.close()


@pytest.fixture
def browser_page():
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p, tempfile.TemporaryDirectory() as profile:
        context = p.chromium.launch_persistent_context(
            profile, executable_path=str(CHROMIUM), args=ARGS, headless=True,
            viewport={"width": 1400, "height": 950})
        page = context.pages[0] if context.pages else context.new_page()
        errors = []
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        page.errors = errors
        yield page
        context.close()


def _pose(page, robot):
    row = page.locator(f"#row-{robot}")
    return float(row.get_attribute("data-x")), float(row.get_attribute("data-y"))


def _log_has(page, text, timeout=90_000):
    page.wait_for_function("t => document.getElementById('log').innerText.includes(t)",
                           arg=text, timeout=timeout)


def test_command_moves_the_robots_and_stop_halts_them(dashboard, browser_page):
    session, web = dashboard
    page = browser_page
    ARTIFACTS.mkdir(exist_ok=True)
    page.goto(web.url)
    page.wait_for_function("document.getElementById('conn').textContent === 'live'")
    page.wait_for_function("document.getElementById('row-uav').dataset.x !== undefined")
    map_before = page.evaluate("document.getElementById('map').toDataURL()")
    uav0 = _pose(page, "uav")

    page.fill("#command", "UAV looking for where number 5 is.")  # paper, Table 1
    page.press("#command", "Enter")
    _log_has(page, "Obtained the task, executing.")
    _log_has(page, "Searching for target with coordinates (")
    _log_has(page, "Mission complete")
    mark = session.world.landmark(5)
    uav = _pose(page, "uav")
    assert math.dist(uav, (mark.x, mark.y)) < 1.0 and math.dist(uav, uav0) > 3.0
    found = page.evaluate("window.multibot.state.landmarks.find(l => l.number === 5)")
    assert math.dist((found["x"], found["y"]), (mark.x, mark.y)) < 0.5
    assert "5 at (" in page.locator("#found").inner_text()
    assert page.evaluate("window.multibot.trails.uav.length") > 5  # drawn on the map
    assert page.evaluate("document.getElementById('map').toDataURL()") != map_before
    page.wait_for_selector("#camera.live", timeout=10_000)  # the UAV camera view streams
    page.screenshot(path=str(ARTIFACTS / "dashboard-mission.png"), full_page=True)

    ugv0 = _pose(page, "ugv")
    page.fill("#command", "The UGV arrives under the UAV")
    page.press("#command", "Enter")
    page.wait_for_function(
        "([x, y]) => { const r = document.getElementById('row-ugv').dataset;"
        " return Math.hypot(r.x - x, r.y - y) > 1.0; }", arg=list(ugv0), timeout=90_000)
    assert page.locator("#stop").is_visible()
    page.click("#stop")
    _log_has(page, "STOP (web): robots braking", timeout=5_000)
    page.wait_for_timeout(1500)  # let it brake
    halted = _pose(page, "ugv")
    page.wait_for_timeout(2000)  # 12 s of simulated time at x6
    assert math.dist(_pose(page, "ugv"), halted) < 0.05
    ugv = session.runtime.backend.sim.snapshot()["robots"]["ugv"]
    assert ugv["v"] == pytest.approx(0.0, abs=1e-3)
    assert math.dist(halted, uav) > 1.0  # it never got there
    _log_has(page, "Mission not completed", timeout=10_000)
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
    ugv0 = _pose(page, "ugv")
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
    _log_has(page, "scored: self-evaluation 9/10, consumption 3/10", timeout=10_000)
    record = session.trials.records()[0]
    assert record["condition"] == "participant" and record["participant"] == "P1"
    assert (record["self_evaluation"], record["consumption"]) == (9, 3)
    assert record["completion_s"] > 0
    assert page.errors == []


def test_with_a_token_the_page_works_and_without_it_nothing_does(tmp_path, browser_page):
    session = Session(seed=2, realtime_factor=2.0, planner=object(),
                      results_path=tmp_path / "trials.jsonl").start()
    web = WebServer(session, "127.0.0.1", _free_port(), token="s3cret-token-0123").start()
    page = browser_page
    try:
        bare = web.url.split("?")[0]
        assert page.goto(bare).status == 403
        assert page.goto(web.url).status == 200
        page.wait_for_function("document.getElementById('conn').textContent === 'live'")
        page.goto(bare)  # the cookie from the first load carries the reads, JS the writes
        page.wait_for_function("document.getElementById('conn').textContent === 'live'")
        page.click("#stop")
        _log_has(page, "STOP (web): robots braking", timeout=5_000)
        assert page.errors == []
    finally:
        web.stop()
        session.close()


def test_a_fleet_dashboard_lists_and_draws_every_robot(tmp_path, browser_page):
    from multibot.sim.worldgen import generate_world

    session = Session(seed=2, realtime_factor=6.0, backend="similarity",
                      results_path=tmp_path / "trials.jsonl",
                      world=generate_world(2, fleet={"uav": 2, "ugv": 2})).start()
    web = WebServer(session, "127.0.0.1", _free_port()).start()
    try:
        page = browser_page
        page.goto(web.url)
        page.wait_for_function("document.getElementById('conn').textContent === 'live'")
        page.wait_for_function("document.getElementById('row-ugv2')?.dataset.x !== undefined")
        for name in ("uav1", "uav2", "ugv1", "ugv2"):
            start = session.world.start(name)
            assert math.dist(_pose(page, name), (start.x, start.y)) < 0.3
        assert page.locator("#row-uav").is_hidden() and page.locator("#row-ugv").is_hidden()
        session.submit("stop uav2")
        _log_has(page, "STOP uav2", timeout=10_000)
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "dashboard-fleet.png"), full_page=True)
        assert page.errors == []
    finally:
        web.stop()
        session.close()
