"""Sessions for the UI tests: the real simulator, planner and dispatcher; only the language
model is scripted (the edge), so a test says exactly which task codes a command yields."""

import json
import threading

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
        backend = ScriptedBackend(library, replies=list(replies), respond=respond)
        planner = Planner(library, backend)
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
