"""The speaker's pitch, which picks the recogniser's frequency warp."""

import numpy as np
import pytest

from multibot.voice.audio import SAMPLE_RATE, Audio, load_wav
from multibot.voice.pitch import median_pitch
from multibot.voice.recognizer import HIGH_VOICE_HZ
from tests.voice.speech import needs_tools, spoken


def voiced(f0: float, seconds: float = 1.0) -> Audio:
    """A buzz at ``f0`` with ten harmonics and a little noise, as a voiced vowel."""
    t = np.arange(int(seconds * SAMPLE_RATE)) / SAMPLE_RATE
    x = sum(np.sin(2 * np.pi * f0 * k * t) / k for k in range(1, 11))
    x = x + 0.05 * np.random.default_rng(1).standard_normal(len(t))
    return Audio(np.round(6000 * x).astype(np.int16))


@pytest.mark.parametrize("f0", [100.0, 130.0, 210.0, 280.0])
def test_the_pitch_of_a_voiced_sound(f0):
    assert median_pitch(voiced(f0)) == pytest.approx(f0, rel=0.05)


def test_silence_noise_and_a_short_clip_have_no_pitch():
    assert median_pitch(Audio(np.zeros(SAMPLE_RATE, dtype=np.int16))) is None
    noise = np.random.default_rng(2).standard_normal(SAMPLE_RATE) * 3000
    assert median_pitch(Audio(np.round(noise).astype(np.int16))) is None
    assert median_pitch(Audio(np.ones(100, dtype=np.int16))) is None


@needs_tools
def test_a_female_voice_is_high_and_a_male_one_is_not(wav_dir):
    text = "the drone flies to three, minus four"
    male = median_pitch(load_wav(spoken(wav_dir, text, "en-gb", 145)))
    female = median_pitch(load_wav(spoken(wav_dir, text, "en-us+f3", 180)))
    assert male is not None and male < HIGH_VOICE_HZ
    assert female is not None and female > HIGH_VOICE_HZ
