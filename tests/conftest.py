"""Shared fixtures. Headless plotting is forced here (STYLE.md §10)."""

import os

import matplotlib
import pytest

matplotlib.use("Agg")
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")


@pytest.fixture(scope="session")
def library():
    from multibot.domain.competency import default_library

    return default_library()
