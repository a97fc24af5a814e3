"""The console's ``voice`` word with a WAV file in place of the microphone."""

import io

import pytest

from multibot.ui.console import Console
from multibot.voice import listen
from multibot.voice.sources import INPUT_ENV, MicrophoneSource, WavSource, default_source
from tests.ui.conftest import reply
from tests.voice.speech import needs_tools, spoken

pytest.importorskip("pocketsphinx")


def _console(session, source):
    out = io.StringIO()
    return Console(session, out=out, colour=False, voice=source), out


@pytest.fixture(scope="module")
def wavs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("console-speech")
    return lambda text: spoken(folder, text)


@needs_tools
def test_a_confident_transcript_runs_like_a_typed_command(make_session, wavs, monkeypatch):
    monkeypatch.setattr(listen, "CONFIRM_BELOW", 0.0)
    monkeypatch.setattr(listen, "WORD_FLOOR", 0.0)  # always sure
    session = make_session([reply(("uav", "takeoff", {"altitude": 5.0}))], realtime_factor=8.0)
    console, out = _console(session, WavSource(wavs("the drone takes off to five meters")))
    console.run_lines(["voice"])
    text = out.getvalue()
    assert "Listening (file " in text and "Heard: " in text
    assert "take" in text.split("Heard: ")[1].splitlines()[0]
    assert "Plan: 1. uav.takeoff(altitude=5.0)" in text and "Mission complete" in text
    assert len(session.backend.calls) == 1


@needs_tools
def test_a_low_confidence_transcript_waits_for_yes(make_session, wavs, monkeypatch):
    monkeypatch.setattr(listen, "CONFIRM_BELOW", 1.01)  # never sure
    session = make_session([reply(("uav", "takeoff", {}))] * 2, realtime_factor=8.0)
    source = WavSource(wavs("drone take off"))
    console, out = _console(session, source)
    console.run_lines(["voice", "n"])
    assert "Run it? y / n" in out.getvalue() and "Not run." in out.getvalue()
    assert session.backend.calls == [] and "Plan:" not in out.getvalue()
    console, out = _console(session, source)
    console.run_lines(["voice", "yes"])
    assert "Plan: 1. uav.takeoff()" in out.getvalue()
    assert len(session.backend.calls) == 1


@needs_tools
def test_a_spoken_stop_halts_at_once_without_the_model(make_session, wavs, gate):
    def slow(messages):
        gate.wait(10)
        return reply(("uav", "takeoff", {}))

    session = make_session(respond=slow)
    session.submit("UAV take off")
    console, out = _console(session, WavSource(wavs("stop")))
    console.handle("voice")
    console.flush()
    assert "STOP (voice): robots " in out.getvalue()  # before the model answered
    gate.set()
    assert session.wait_idle(10)
    log = [e.text for e in session.events.since(0)]
    assert any("stopped while planning" in t for t in log)
    assert not any(t.startswith("Plan:") for t in log)
    assert len(session.backend.calls) == 1  # only the typed command ever reached it


def test_without_a_microphone_the_console_says_what_to_do(make_session, monkeypatch):
    sd = pytest.importorskip("sounddevice", exc_type=OSError)
    try:
        sd.query_devices(kind="input")
        pytest.skip("this machine has a microphone")
    except (sd.PortAudioError, ValueError):
        pass
    session = make_session()
    console, out = _console(session, MicrophoneSource())
    console.run_lines(["voice"])
    assert "voice: no microphone" in out.getvalue() and INPUT_ENV in out.getvalue()
    assert session.backend.calls == []


def test_the_environment_points_the_console_at_a_wav(monkeypatch, tmp_path):
    monkeypatch.delenv(INPUT_ENV, raising=False)
    assert isinstance(default_source(), MicrophoneSource)
    monkeypatch.setenv(INPUT_ENV, str(tmp_path / "cmd.wav"))
    source = default_source()
    assert isinstance(source, WavSource) and source.path == tmp_path / "cmd.wav"


def test_a_missing_wav_is_one_line_and_nothing_moves(make_session, tmp_path):
    session = make_session()
    console, out = _console(session, WavSource(tmp_path / "none.wav"))
    console.run_lines(["voice"])
    assert "voice: no such file" in out.getvalue()
    assert session.backend.calls == []
