"""Shared world fixtures of the simulator tests (YAML files in tests/sim/worlds/)."""

from pathlib import Path

import pytest

from multibot.sim.world import load_world

WORLDS = Path(__file__).parent / "worlds"


@pytest.fixture
def corridor():
    return load_world(WORLDS / "corridor.yaml")
