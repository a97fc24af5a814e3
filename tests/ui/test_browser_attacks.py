"""A real browser as the attacker: a page served from another origin on loopback (another port
of 127.0.0.1), and a sandboxed frame in it (``Origin: null``), try to stop the robots, send a
command, read the live state over the WebSocket and frame the dashboard. All refused.

Debian's chromium driven by Playwright (``browser_page``, tests/ui/conftest.py).
"""

import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from multibot.ui.server import WebServer
from tests.ui.conftest import free_port, needs_chromium

pytestmark = needs_chromium

ATTACK = """
window.results = {ws_messages: 0, ws_closed: false, posts: 0};
const D = "http://127.0.0.1:%(port)d";
async function attack() {
  for (const [path, body] of [["/api/stop", ""],
                              ["/api/command", '{"text": "UAV take off"}'],
                              ["/api/mode", '{"mode": "participant"}']]) {
    try {
      await fetch(D + path, {method: "POST", mode: "no-cors", body: body,
                             headers: {"Content-Type": "text/plain"}});
      results.posts += 1;
    } catch (e) { results.post_error = String(e); }
  }
  const ws = new WebSocket("ws://127.0.0.1:%(port)d/ws");
  ws.onmessage = () => { results.ws_messages += 1; };
  ws.onclose = () => { results.ws_closed = true; };
  await new Promise(r => setTimeout(r, 1500));
  results.done = true;
  if (window.parent !== window) window.parent.postMessage(results, "*");
}
attack();
"""


def _attacker_pages(dashboard_port):
    script = ATTACK % {"port": dashboard_port}
    sandboxed = script.replace('"', "&quot;")
    return {
        "/": f"<!doctype html><title>evil</title><script>{script}</script>"
             f'<iframe id="frame" src="http://127.0.0.1:{dashboard_port}/"></iframe>',
        "/null": "<!doctype html><title>evil null</title><script>"
                 "window.addEventListener('message', e => { window.results = e.data; });"
                 f'</script><iframe sandbox="allow-scripts" srcdoc="<script>{sandboxed}'
                 '</script>"></iframe>',
    }


@pytest.fixture
def attacker():
    """A plain web server on another port of 127.0.0.1: another origin."""
    pages = {}

    class Handler(BaseHTTPRequestHandler):
        def do_GET(self):  # noqa: N802
            body = pages.get(self.path.split("?")[0], "").encode()
            self.send_response(200 if body else 404)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, *args):
            pass

    server = ThreadingHTTPServer(("127.0.0.1", free_port()), Handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield server.server_address[1], pages
    server.shutdown()
    server.server_close()


@pytest.fixture
def dashboard(make_session):
    session = make_session(realtime_factor=2.0)
    web = WebServer(session, "127.0.0.1", free_port()).start()
    yield session, web
    web.stop()


def _untouched(session):
    kinds = {e.kind for e in session.events.since(0)}
    assert "stop" not in kinds and "command" not in kinds and "mode" not in kinds, kinds
    assert session.mode == "multibotgpt"


@pytest.mark.parametrize("page_path", ["/", "/null"])
def test_a_foreign_page_cannot_stop_command_or_watch(
        dashboard, attacker, browser_page, page_path):
    session, web = dashboard
    port, pages = attacker
    pages.update(_attacker_pages(web.port))
    page = browser_page
    page.goto(f"http://127.0.0.1:{port}{page_path}")
    page.wait_for_function("window.results && window.results.done === true", timeout=20_000)
    results = page.evaluate("window.results")
    assert results["posts"] == 3  # the requests were sent (opaque answers)...
    assert results["ws_messages"] == 0 and results["ws_closed"]  # ... and the state never read
    _untouched(session)


def test_the_dashboard_cannot_be_framed(dashboard, attacker, browser_page):
    _, web = dashboard
    port, pages = attacker
    pages.update(_attacker_pages(web.port))
    page = browser_page
    page.goto(f"http://127.0.0.1:{port}/")
    page.wait_for_function("window.results && window.results.done === true", timeout=20_000)
    children = [f for f in page.frames if f != page.main_frame]
    assert children, "the attacker's frame is missing"
    for frame in children:
        try:
            shown = frame.evaluate("!!document.getElementById('conn')")
        except Exception:  # noqa: BLE001 - a blocked frame may refuse to run script at all
            shown = False
        assert not shown, f"the dashboard rendered inside a foreign frame ({frame.url})"
    # the same browser opens the dashboard itself: it works there, within its CSP
    refused = []
    page.on("console", lambda m: refused.append(m.text) if "Content Security Policy" in m.text
            else None)
    page.goto(web.url)
    page.wait_for_function("document.getElementById('conn').textContent === 'live'",
                           timeout=20_000)
    page.wait_for_timeout(1500)  # the camera and map images load
    assert refused == []
