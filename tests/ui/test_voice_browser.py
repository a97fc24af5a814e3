"""Push-to-talk in headless Chromium with a WAV as its microphone: hold the button, see the
transcript in the command box, run it, see the robots move."""

import math

import pytest

from multibot.ui.server import WebServer
from multibot.ui.session import Session
from tests.ui.conftest import ARTIFACTS, free_port, log_has, needs_chromium, pose
from tests.voice.speech import needs_tools, spoken

pytestmark = [*needs_chromium, needs_tools]
pytest.importorskip("pocketsphinx")

COMMAND = "the car drives to the point two, three"
SPEECH_S = 4.0  # [s] the recording with the silence after it


@pytest.fixture
def dashboard(tmp_path):
    session = Session(seed=2, realtime_factor=6.0, backend="tuned",
                      results_path=tmp_path / "trials.jsonl").start()
    web = WebServer(session, "127.0.0.1", free_port()).start()
    yield session, web
    web.stop()
    session.close()


@pytest.fixture
def microphone_page(tmp_path, open_page):
    wav = spoken(tmp_path, COMMAND, silence_after=1.5)
    return open_page("--use-fake-ui-for-media-stream", "--use-fake-device-for-media-stream",
                     f"--use-file-for-fake-audio-capture={wav}%noloop")


def test_push_to_talk_fills_the_command_box_and_the_robots_move(dashboard, microphone_page):
    session, web = dashboard
    page = microphone_page
    page.goto(web.url)
    page.wait_for_function("document.getElementById('conn').textContent === 'live'")
    page.wait_for_function("document.getElementById('row-ugv').dataset.x !== undefined")
    ugv0 = pose(page, "ugv")
    page.locator("#talk").hover()  # scrolls it into view
    page.mouse.down()
    try:
        page.wait_for_function("document.getElementById('talk').classList.contains('held')",
                               timeout=10_000)
    except Exception:
        raise AssertionError(page.locator("#log").inner_text()[-600:] + str(page.errors)) from None
    page.wait_for_timeout(SPEECH_S * 1000)
    page.mouse.up()
    try:
        page.wait_for_function("document.getElementById('command').value.length > 0",
                               timeout=30_000)
    except Exception:  # say what the page said instead
        raise AssertionError(page.locator("#log").inner_text()[-600:]) from None
    heard = page.input_value("#command")
    assert "two" in heard and "three" in heard, heard
    assert session.busy is False  # nothing moves before the operator accepts it
    log_has(page, f'heard "{heard}"', timeout=5_000)
    page.screenshot(path=str(ARTIFACTS / "dashboard-voice-heard.png"), full_page=True)
    page.click("#send")
    log_has(page, "Plan: 1. ugv.goPosition(x=2.0, y=3.0)", timeout=30_000)
    page.wait_for_function(
        "([x, y]) => { const r = document.getElementById('row-ugv').dataset;"
        " return Math.hypot(r.x - x, r.y - y) > 1.0; }", arg=list(ugv0), timeout=90_000)
    assert math.dist(pose(page, "ugv"), ugv0) > 1.0
    page.keyboard.press("Escape")  # STOP is still one keystroke away
    log_has(page, "STOP (web): robots ", timeout=5_000)
    assert page.errors == []
