"""Fixtures for the voice tests: a recogniser per test session, a folder of spoken WAVs."""

import pytest


@pytest.fixture(scope="session")
def wav_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("speech")


@pytest.fixture(scope="session")
def recognizer(tmp_path_factory):
    pytest.importorskip("pocketsphinx")
    from multibot.voice.recognizer import Recognizer

    return Recognizer("library")


@pytest.fixture(scope="session")
def tuned_planner():
    from multibot.core.planner import make_planner

    planner = make_planner("tuned")
    planner.memory_turns = 0
    yield planner
    planner.close()
