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


def test_figures_per_voice_and_a_subset_of_voices():
    from multibot.bench.voice import format_report, per_voice, summarise, utterances

    assert {u.voice for u in utterances(["stop"], (None,), (("en-gb", 145),))} == {"en-gb"}
    row = {"command": "stop", "speed": 160, "condition": "clean", "transcript": "stop",
           "confidence": 0.9, "errors": 0, "words": 1, "decode_s": 0.1, "total_s": 0.1,
           "audio_s": 1.0, "load_s": 1.0}
    rows = {"library": [row | {"voice": "en-us", "correct": True},
                        row | {"voice": "en-us", "correct": False, "errors": 1},
                        row | {"voice": "en-gb", "correct": True}]}
    by_voice = {v["voice"]: v for v in per_voice(rows)}
    assert by_voice["en-us 160 wpm"]["plan_accuracy"] == 0.5
    assert by_voice["en-us 160 wpm"]["wer"] == 0.5
    assert by_voice["en-gb 160 wpm"]["plan_accuracy"] == 1.0
    report = {"commands": 1, "voices": ["en-us 160 wpm", "en-gb 160 wpm"],
              "summary": summarise(rows), "per_voice": per_voice(rows)}
    text = format_report(report)
    assert "| library | en-us 160 wpm | clean | 2 | 50.0 % | 50.0 % |" in text


def test_the_second_frozen_set_and_its_voices():
    from multibot.bench.voice import NEW_VOICES, SETS, VOICES, commands_path

    name, voices = SETS["new"]
    commands = load_commands(commands_path(name))
    assert len(commands) == 46 and "drone 2 take off" in commands
    assert not set(commands) & set(load_commands())  # phrased apart from the first set
    assert voices == VOICES + NEW_VOICES and SETS["old"] == ("commands.txt", VOICES)


def test_dev_commands_are_generated_and_said_as_words():
    from multibot.bench.voice import dev_commands
    from multibot.voice.language import spoken_words

    dev = dev_commands(30, seed=5)
    assert len(dev) == 30 and dev == dev_commands(30, seed=5) != dev_commands(30, seed=6)
    assert all(c.isascii() and c == " ".join(spoken_words(c)) for c in dev)
    assert not any(ch.isdigit() for c in dev for ch in c)  # numbers as words
    assert not set(dev) & set(load_commands())


def test_confirmations_count_right_plans_asked_and_wrong_ones_run_unasked():
    from multibot.bench.voice import confirmations

    rows = [{"correct": True, "confidence": 0.9}, {"correct": True, "confidence": 0.2},
            {"correct": False, "confidence": 0.8, "runs": True},
            {"correct": False, "confidence": 0.1, "runs": True},
            {"correct": False, "confidence": 0.9, "runs": False}]  # refused: nothing moves
    c = confirmations(rows, lambda r: r["confidence"] >= 0.5)
    assert c["right_asked"] == 0.5 and c["wrong_unasked"] == 0.5
    assert c["right"] == 2 and c["wrong_that_would_run"] == 2
    assert confirmations(rows, lambda r: True)["right_asked"] == 0.0


def test_a_plan_runs_unasked_only_when_both_scores_are_high():
    from multibot.voice.listen import Heard, runs_unasked

    assert runs_unasked(0.9, 0.5)
    assert not runs_unasked(0.9, 0.1)  # one word barely heard: ask, whatever the numbers say
    assert not runs_unasked(0.5, 0.9)
    assert not Heard("drone take off", 0.95, None, lowest_posterior=0.05).confident
