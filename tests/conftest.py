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


@pytest.fixture(autouse=True)
def _audit_in_a_temporary_directory(tmp_path_factory, monkeypatch):
    """No test writes an audit log into the home directory (multibot/audit.py)."""
    monkeypatch.setenv("MULTIBOT_AUDIT_DIR", str(tmp_path_factory.mktemp("audit")))
