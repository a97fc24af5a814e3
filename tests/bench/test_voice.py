"""Pieces of ``multibot bench voice``: word errors, what espeak-ng is given, noise at an SNR."""

import numpy as np
import pytest

from multibot.bench.voice import add_noise, as_said, load_commands, word_errors
from multibot.voice.audio import SAMPLE_RATE, Audio
from tests.voice.speech import needs_tools


def test_word_errors_count_substitutions_deletions_insertions():
    ref = "the drone takes off".split()
    assert word_errors(ref, ref) == 0
    assert word_errors(ref, "the drone take off".split()) == 1
    assert word_errors(ref, "drone takes off now please".split()) == 3
    assert word_errors(ref, []) == 4 and word_errors([], ["x"]) == 1


def test_acronyms_are_spelled_for_the_speech_synthesiser():
    assert as_said("UAV, go under the ugv") == "U.A.V., go under the U.G.V."
    assert as_said("the UAVs") == "the U.A.V.s"
    assert as_said("uavx") == "uavx"


def test_the_frozen_command_set():
    commands = load_commands()
    assert len(commands) == 42 and "stop" in commands
    assert not any(c.startswith("#") for c in commands)


@needs_tools
@pytest.mark.parametrize("snr", [0.0, 10.0, 20.0])
def test_noise_is_added_at_the_asked_snr(snr):
    t = np.arange(SAMPLE_RATE) / SAMPLE_RATE
    speech = np.round(8000 * np.sin(2 * np.pi * 300 * t)).astype(np.int16)
    noisy = add_noise(Audio(speech), snr, seed=1)
    noise = noisy.samples.astype(float) - speech
    measured = 10 * np.log10(np.mean(speech.astype(float) ** 2) / np.mean(noise ** 2))
    assert measured == pytest.approx(snr, abs=0.3)
    other = add_noise(Audio(speech), snr, seed=2)
    assert not np.array_equal(other.samples, noisy.samples)
