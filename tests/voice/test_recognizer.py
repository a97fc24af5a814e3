"""Recognition of generated WAVs: the exact transcript may vary, the plan must not."""

import numpy as np
import pytest

from multibot.bench.nlu import tasks_match
from multibot.voice.audio import SAMPLE_RATE, Audio, load_wav
from multibot.voice.overrides import spoken_override
from multibot.voice.recognizer import HIGH_VOICE_WARP
from tests.voice.speech import needs_tools, spoken

pytestmark = needs_tools

COMMANDS = [
    ("the drone takes off to five meters", "en-us", 160),
    ("the UAV searches for the number seven", "en-us", 170),
    ("the car drives to the point two, minus three", "en-us", 150),
    ("UGV go to the number four", "en-gb", 140),
    ("the drone searches for the number nine", "en-us+f3", 180),  # high voice: warped
    ("the drone returns to base", "en-us", 160),  # tasks beyond the paper's six
    ("the drone hovers for five seconds", "en-us", 160),
    ("could the car go to the number three please", "en-us", 160),
]


@pytest.mark.parametrize("text,voice,speed", COMMANDS)
def test_the_spoken_command_plans_like_the_typed_one(text, voice, speed, recognizer,
                                                     tuned_planner, wav_dir):
    heard = recognizer.transcribe(load_wav(spoken(wav_dir, text, voice, speed)))
    assert heard.text and 0.0 < heard.confidence <= 1.0
    assert 0.0 < heard.lowest_posterior <= 1.0
    assert heard.seconds < 5.0
    typed = tuned_planner.plan(text)
    assert typed.ok and typed.tasks
    said = tuned_planner.plan(heard.text)
    assert tasks_match(typed.to_dict()["tasks"], said.to_dict()["tasks"]), heard.text


@pytest.mark.parametrize("word", ["stop", "hold", "land"])
def test_spoken_overrides_are_heard(word, recognizer, wav_dir):
    heard = recognizer.transcribe(load_wav(spoken(wav_dir, word)))
    assert spoken_override(heard.text) == word


def test_silence_is_heard_as_nothing(recognizer):
    heard = recognizer.transcribe(Audio(np.zeros(SAMPLE_RATE, dtype=np.int16)))
    assert heard.text == "" and heard.confidence == 0.0


def test_the_generic_model_is_there_for_comparison(wav_dir):
    from multibot.voice.recognizer import Recognizer

    heard = Recognizer("generic").transcribe(load_wav(spoken(wav_dir, "stop")))
    assert isinstance(heard.text, str) and heard.seconds >= 0.0


def test_a_high_voice_is_decoded_with_the_warped_decoder(recognizer, wav_dir):
    high = load_wav(spoken(wav_dir, "drone take off", "en-us+f3", 180))
    low = load_wav(spoken(wav_dir, "drone take off", "en-us", 160))
    assert recognizer._decoder_for(high) is recognizer._high_decoder
    assert recognizer._decoder_for(low) is recognizer._decoder
    assert recognizer._high_decoder.config["warp_params"] == HIGH_VOICE_WARP
