"""Offline speech recognition with pocketsphinx (CMU Sphinx), its en-US model from the wheel.

The recording first goes through WebRTC's noise suppression and gain control, then gets a
faint noise floor (see ``with_noise_floor``). Two language models over the same acoustic model
(``en-us``, shipped inside the pocketsphinx wheel: nothing is downloaded):

- ``library`` (the default): the trigram of ``multibot/voice/language.py``, generated from the
  competency library, with a ~400-word dictionary;
- ``generic``: the general US-English trigram and the full CMU dictionary (134 000 words) that
  ship with pocketsphinx.

``Recognizer.transcribe(audio)`` decodes a whole utterance and returns the words, a confidence
and the decoding time. The confidence starts from the decoder's own: the posterior probability
of each recognised word in the word lattice (forward-backward); ``confidence.py`` turns the
posteriors into a calibrated probability that the transcript's plan is right. A decoder is
not thread-safe: calls are serialised by a lock.
"""

from __future__ import annotations

import os
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from multibot.domain.competency import CompetencyLibrary, default_library
from multibot.domain.errors import MultibotError
from multibot.voice.audio import SAMPLE_RATE, Audio
from multibot.voice.confidence import calibrated

LanguageModel = Literal["library", "generic"]
MODELS: tuple[LanguageModel, ...] = ("library", "generic")
FILLERS = frozenset({"<s>", "</s>", "<sil>", "[NOISE]", "<unk>"})
AUTO_GAIN_DBFS, NOISE_SUPPRESSION = 10, 3  # webrtc-noise-gain: target level, strength 0-4
FRAME_BYTES = SAMPLE_RATE // 100 * 2  # 10 ms of 16-bit samples
NOISE_FLOOR_DB = 30.0  # [dB] below the recording's power: the floor added before decoding
DECODER_OPTIONS: dict[str, Any] = {  # tuned on generated commands (bench voice --dev)
    "lw": 9.0,  # language weight (pocketsphinx's default 6.5: WER 41 % -> 40 %)
    "beam": 1e-80,  # wider than the defaults (1e-48, 1e-36, 1e-48): 40 % -> 39 %
    "wbeam": 1e-60,
    "pbeam": 1e-80,
    "dither": True,
}
HIGH_VOICE_HZ = 165.0  # [Hz] median pitch from which a voice is decoded with the warp below
HIGH_VOICE_WARP = "1.2"  # inverse-linear frequency warp (dev, female voice: WER 15 % -> 11 %)


def suppress_noise(audio: Audio, gain_dbfs: int = AUTO_GAIN_DBFS,
                   level: int = NOISE_SUPPRESSION) -> Audio:
    """WebRTC's noise suppression and automatic gain (``webrtc-noise-gain``, the front end
    Home Assistant's voice pipeline uses), 10 ms at a time. Measured on generated commands
    with pink noise at 10 dB SNR: word error rate 32 % -> 28 %; clean speech unchanged."""
    try:
        from webrtc_noise_gain import AudioProcessor
    except ImportError:  # optional: the recogniser works without it
        return audio
    processor = AudioProcessor(gain_dbfs, level)
    pcm, out = audio.pcm(), bytearray()
    for i in range(0, len(pcm) - FRAME_BYTES + 1, FRAME_BYTES):
        out += processor.Process10ms(pcm[i:i + FRAME_BYTES]).audio
    return Audio(np.frombuffer(bytes(out), dtype="<i2").copy())


def with_noise_floor(audio: Audio, below_db: float = NOISE_FLOOR_DB) -> np.ndarray:
    """The samples plus seeded white noise ``below_db`` under their mean power.

    The decoder normalises its features by their mean over the utterance (batch CMN); stretches
    of digital silence (synthetic speech, a browser's noise suppression, zero padding) drag that
    mean far down and the words are misheard. A floor such as any microphone has fixes it:
    measured on generated commands, word error rate 39 % -> 15 %."""
    x = audio.samples.astype(np.float64)
    power = float(np.mean(x ** 2))
    if power <= 0.0:
        return audio.samples
    noise = np.random.default_rng(0).standard_normal(len(x)) * np.sqrt(power) \
        * 10 ** (-below_db / 20)
    return np.clip(np.round(x + noise), -32768, 32767).astype("<i2")


class RecognizerError(MultibotError):
    """The recogniser could not be started (pocketsphinx missing or its model broken)."""


@dataclass(frozen=True)
class Transcript:
    """What was heard: the words, the decoder's confidence in [0, 1], decoding time [s]."""

    text: str
    confidence: float  # calibrated: the probability that the plan is the spoken one's
    seconds: float
    words: tuple[tuple[str, float], ...] = field(default=())  # (word, posterior)
    lowest_posterior: float = 0.0  # of any word (the confidence before calibration)

    def to_dict(self) -> dict[str, Any]:
        return {"transcript": self.text, "confidence": round(self.confidence, 3),
                "decode_s": round(self.seconds, 3),
                "words": [{"word": w, "p": round(p, 3)} for w, p in self.words]}


def _decoder_config(model: LanguageModel, library: CompetencyLibrary) -> dict[str, Any]:
    try:
        from pocketsphinx import get_model_path
    except ImportError as exc:
        raise RecognizerError("voice needs pocketsphinx: pip install 'multibot[voice]' "
                              f"({exc})") from None
    base = Path(get_model_path()) / "en-us"
    config: dict[str, Any] = {"hmm": str(base / "en-us"), "samprate": float(SAMPLE_RATE),
                              "loglevel": "FATAL", "logfn": os.devnull}
    if model == "library":
        from multibot.voice.language import library_language

        try:
            files = library_language(library)
        except ImportError as exc:  # kaldingram: the [voice] extra
            raise RecognizerError("voice needs kaldingram: pip install 'multibot[voice]' "
                                  f"({exc})") from None
        config.update(lm=str(files.lm), dict=str(files.dictionary), **DECODER_OPTIONS)
    elif model == "generic":
        config.update(lm=str(base / "en-us.lm.bin"), dict=str(base / "cmudict-en-us.dict"))
    else:
        raise RecognizerError(f"unknown language model {model!r}: one of {', '.join(MODELS)}")
    return config


class Recognizer:
    """A pocketsphinx decoder with the chosen language model; ``transcribe`` one utterance."""

    def __init__(self, model: LanguageModel = "library",
                 library: CompetencyLibrary | None = None, *,
                 noise_floor_db: float | None = NOISE_FLOOR_DB, denoise: bool = True,
                 warp: bool = True, **options: Any) -> None:
        self.model = model
        self.noise_floor_db = noise_floor_db
        self.denoise = denoise
        config = _decoder_config(model, library or default_library())
        config.update(options)
        from pocketsphinx import Decoder

        try:
            self._decoder = Decoder(**config)
            self._high_decoder = Decoder(**{**config, "warp_type": "inverse_linear",
                                         "warp_params": HIGH_VOICE_WARP}) if warp else None
        except (RuntimeError, ValueError, OSError) as exc:
            raise RecognizerError(f"the recogniser could not start: {exc}") from None
        self._lock = threading.Lock()

    def _decoder_for(self, audio: Audio) -> Any:
        """The warped decoder for a high voice (see ``multibot/voice/pitch.py``), else the
        plain one."""
        if self._high_decoder is None:
            return self._decoder
        from multibot.voice.pitch import median_pitch

        pitch = median_pitch(audio)
        return self._high_decoder if pitch is not None and pitch >= HIGH_VOICE_HZ \
            else self._decoder

    @staticmethod
    def _decode(decoder: Any, pcm: bytes) -> tuple[tuple[str, float], ...]:
        """(word, posterior) of one utterance; empty when nothing was heard."""
        decoder.start_utt()
        decoder.process_raw(pcm, no_search=False, full_utt=True)
        decoder.end_utt()
        if decoder.hyp() is None:
            return ()
        return tuple((seg.word.split("(")[0], float(seg.prob)) for seg in decoder.seg()
                     if seg.word not in FILLERS and not seg.word.startswith("+"))

    def transcribe(self, audio: Audio) -> Transcript:
        """Decode one utterance; an empty transcript (confidence 0) when nothing was heard."""
        with self._lock:
            t0 = time.perf_counter()
            decoder = self._decoder_for(audio)
            if self.denoise:
                audio = suppress_noise(audio)
            pcm = audio.pcm() if self.noise_floor_db is None else \
                with_noise_floor(audio, self.noise_floor_db).tobytes()
            words = self._decode(decoder, pcm)
            elapsed = time.perf_counter() - t0
        text = " ".join(w for w, _ in words)
        if not text:
            return Transcript("", 0.0, elapsed)
        return Transcript(text, calibrated(words), elapsed, words, min(p for _, p in words))


_shared: dict[tuple[str, int], Recognizer] = {}
_shared_lock = threading.Lock()


def shared_recognizer(model: LanguageModel = "library",
                      library: CompetencyLibrary | None = None) -> Recognizer:
    """One recogniser per model and library for the process (the console and the server)."""
    lib = library or default_library()
    key = (model, id(lib))
    with _shared_lock:
        if key not in _shared:
            _shared[key] = Recognizer(model, lib)
        return _shared[key]
