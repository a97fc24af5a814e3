"""Sessions for the UI tests: the real simulator, planner and dispatcher; only the language
model is scripted (the edge), so a test says exactly which task codes a command yields.

The browser tests' one headless Chromium (Debian's, driven by Playwright): ``open_page`` starts
it, with extra command-line flags where a test needs them (a fake microphone), and
``browser_page`` is the plain page; ``needs_chromium`` marks a module that uses them."""

import json
import socket
import tempfile
import threading
from pathlib import Path

import pytest

from multibot.core.planner import Planner
from multibot.llm.scripted import ScriptedBackend
from multibot.ui.session import Session


def reply(*tasks):
    """A model reply with these task codes: ("uav", "takeoff", {}), ..."""
    return json.dumps({"tasks": [{"robot": r, "task": t, "params": p} for r, t, p in tasks]})


@pytest.fixture
def make_session(tmp_path, library):
    made = []

    def make(replies=(), respond=None, *, seed=3, realtime_factor=4.0, **options):
        lib = library
        world = options.get("world")
        if world is not None:  # the planner knows the world's site and fleet, as the session
            lib = library.for_site(world.site).for_fleet(r.name for r in world.robots)
        backend = ScriptedBackend(lib, replies=list(replies), respond=respond)
        planner = Planner(lib, backend)
        session = Session(seed=seed, realtime_factor=realtime_factor, planner=planner,
                          results_path=tmp_path / "trials.jsonl", **options).start()
        session.backend = backend
        made.append(session)
        return session

    yield make
    for session in made:
        session.close()


@pytest.fixture
def gate():
    """An Event a scripted model waits on: the command stays 'planning' until it is set."""
    event = threading.Event()
    yield event
    event.set()


CHROMIUM = Path("/usr/bin/chromium")
ARTIFACTS = Path(__file__).resolve().parents[2] / "artifacts"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
needs_chromium = [
    pytest.mark.browser,
    pytest.mark.skipif(not CHROMIUM.exists(), reason="Debian's chromium is missing at "
                       "/usr/bin/chromium: run scripts/install-browser.sh"),
]


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def pose(page, robot):
    """(x, y) of ``robot`` as the dashboard's robot table shows it."""
    row = page.locator(f"#row-{robot}")
    return float(row.get_attribute("data-x")), float(row.get_attribute("data-y"))


def log_has(page, text, timeout=90_000):
    page.wait_for_function("t => document.getElementById('log').innerText.includes(t)",
                           arg=text, timeout=timeout)


@pytest.fixture
def open_page():
    """``open_page(*flags)``: a page of a fresh headless Chromium (its own profile) started with
    ``ARGS`` and ``flags``; ``page.errors`` collects the page's uncaught errors."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p, tempfile.TemporaryDirectory() as root:
        contexts = []

        def start(*flags):
            profile = tempfile.mkdtemp(dir=root)
            context = p.chromium.launch_persistent_context(
                profile, executable_path=str(CHROMIUM), args=[*ARGS, *flags], headless=True,
                viewport={"width": 1400, "height": 950})
            contexts.append(context)
            page = context.pages[0] if context.pages else context.new_page()
            errors = []
            page.on("pageerror", lambda exc: errors.append(str(exc)))
            page.errors = errors
            return page

        yield start
        for context in contexts:
            context.close()


@pytest.fixture
def browser_page(open_page):
    return open_page()
