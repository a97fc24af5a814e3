"""Fixtures of the robot layer's tests: the kinematic test double and a dispatcher on it."""

import pytest

from multibot.core.dispatch import Dispatcher
from multibot.domain.landmarks import LandmarkLibrary
from tests.robots.fakes import FakeTeam, FakeWorld, fake_pixel_to_floor

BOXES = [(-3.0, -6.0, -1.0, 4.0), (2.0, -2.0, 4.0, 8.0)]
MARKS = {6: (5.5, 6.0), 3: (-6.0, 5.0), 8: (7.0, -7.5)}


@pytest.fixture
def fake():
    return FakeTeam(FakeWorld(boxes=list(BOXES), landmarks=dict(MARKS)))


@pytest.fixture
def dispatcher(fake, library):
    events = []
    d = Dispatcher(fake.team(), library, LandmarkLibrary(), detector=fake.detector(),
                   pixel_to_floor=fake_pixel_to_floor, on_event=events.append)
    d.test_events = events
    yield d
    d.close()
