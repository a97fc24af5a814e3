"""Recordings in, 16 kHz mono 16-bit samples out: what the recogniser decodes.

A WAV file (RIFF/WAVE, integer PCM of 8, 16, 24 or 32 bits, or 32-bit float, any rate, any
number of channels, ``WAVE_FORMAT_EXTENSIBLE`` too, which the standard ``wave`` module refuses
on 3.11) is read by its RIFF chunks, mixed down to mono and resampled to 16 kHz with a
polyphase filter (scipy). Anything else is an ``AudioError`` with a one-line reason: not a WAV,
empty, too long, unreadable.
"""

from __future__ import annotations

import io
import struct
import wave
from dataclasses import dataclass
from math import gcd
from pathlib import Path

import numpy as np
from scipy.signal import resample_poly

from multibot.domain.errors import MultibotError

SAMPLE_RATE = 16000  # [Hz] what the acoustic model was trained on
MAX_SECONDS = 30.0  # [s] a spoken command is a sentence or two
MIN_SECONDS = 0.1  # [s] shorter is a click, not a command
FORMAT_PCM, FORMAT_FLOAT, FORMAT_EXTENSIBLE = 1, 3, 0xFFFE


class AudioError(MultibotError):
    """A recording that cannot be used; the message is one line for the operator."""


@dataclass(frozen=True)
class Audio:
    """Mono 16-bit samples at ``SAMPLE_RATE``."""

    samples: np.ndarray  # int16

    @property
    def seconds(self) -> float:
        return len(self.samples) / SAMPLE_RATE

    def pcm(self) -> bytes:
        """Little-endian 16-bit PCM, as the decoder reads it."""
        return self.samples.astype("<i2").tobytes()

    def to_wav(self) -> bytes:
        """The recording as a 16 kHz mono 16-bit WAV file."""
        return encode_wav(self.samples, SAMPLE_RATE)


def encode_wav(samples: np.ndarray, rate: int) -> bytes:
    """Mono int16 ``samples`` as WAV bytes."""
    buf = io.BytesIO()
    with wave.open(buf, "wb") as out:
        out.setnchannels(1)
        out.setsampwidth(2)
        out.setframerate(rate)
        out.writeframes(np.asarray(samples, dtype="<i2").tobytes())
    return buf.getvalue()


def _chunks(data: bytes) -> dict[bytes, bytes]:
    """The RIFF chunks of a WAVE file (first of each id)."""
    if len(data) < 12 or data[:4] != b"RIFF" or data[8:12] != b"WAVE":
        raise AudioError("not a WAV file (no RIFF/WAVE header)")
    chunks: dict[bytes, bytes] = {}
    pos = 12
    while pos + 8 <= len(data):
        cid, size = data[pos:pos + 4], struct.unpack("<I", data[pos + 4:pos + 8])[0]
        chunks.setdefault(cid, data[pos + 8:pos + 8 + size])
        pos += 8 + size + (size & 1)
    if b"fmt " not in chunks or b"data" not in chunks:
        raise AudioError("a broken WAV file (no fmt or data chunk)")
    return chunks


def _decode(fmt: bytes, payload: bytes) -> tuple[np.ndarray, int]:
    """(float samples in [-1, 1], shape frames x channels; rate) from a fmt and data chunk."""
    if len(fmt) < 16:
        raise AudioError("a broken WAV file (short fmt chunk)")
    tag, channels, rate, _, block, bits = struct.unpack("<HHIIHH", fmt[:16])
    if tag == FORMAT_EXTENSIBLE and len(fmt) >= 26:
        tag = struct.unpack("<H", fmt[24:26])[0]  # the sub-format GUID starts with the tag
    if channels < 1 or rate < 4000 or rate > 192000 or block < 1:
        raise AudioError(f"a WAV file with {channels} channels at {rate} Hz is not a recording")
    width = block // channels
    frames = len(payload) // block
    raw = payload[:frames * block]
    if tag == FORMAT_FLOAT and bits == 32:
        x = np.frombuffer(raw, dtype="<f4").astype(np.float64)
    elif tag == FORMAT_PCM and width == 1:
        x = (np.frombuffer(raw, dtype=np.uint8).astype(np.float64) - 128.0) / 128.0
    elif tag == FORMAT_PCM and width == 2:
        x = np.frombuffer(raw, dtype="<i2") / 32768.0
    elif tag == FORMAT_PCM and width == 3:
        b = np.frombuffer(raw, dtype=np.uint8).reshape(-1, 3).astype(np.int32)
        v = b[:, 0] | (b[:, 1] << 8) | (b[:, 2] << 16)
        x = np.where(v >= 1 << 23, v - (1 << 24), v) / float(1 << 23)
    elif tag == FORMAT_PCM and width == 4:
        x = np.frombuffer(raw, dtype="<i4") / float(1 << 31)
    else:
        raise AudioError(f"unsupported WAV encoding (format {tag}, {bits} bits): "
                         "use PCM or 32-bit float")
    return np.nan_to_num(x.reshape(frames, channels)), rate


def read_wav(data: bytes) -> Audio:
    """Decode WAV bytes to 16 kHz mono; ``AudioError`` for anything that is not a usable WAV."""
    chunks = _chunks(data)
    samples, rate = _decode(chunks[b"fmt "], chunks[b"data"])
    seconds = len(samples) / rate
    if seconds < MIN_SECONDS:
        raise AudioError(f"the recording is empty ({seconds:.2f} s)")
    if seconds > MAX_SECONDS:
        raise AudioError(f"the recording is {seconds:.0f} s long; at most {MAX_SECONDS:.0f} s")
    mono = samples.mean(axis=1)
    if rate != SAMPLE_RATE:
        g = gcd(SAMPLE_RATE, rate)
        mono = resample_poly(mono, SAMPLE_RATE // g, rate // g)
    return Audio(np.clip(np.round(mono * 32768.0), -32768, 32767).astype(np.int16))


def load_wav(path: str | Path) -> Audio:
    """Read a WAV file; ``AudioError`` (one line) when it is missing, unreadable or no WAV."""
    p = Path(path)
    if not p.is_file():
        raise AudioError(f"no such file: {p}")
    size = p.stat().st_size
    if size > 64 * 1024 * 1024:
        raise AudioError(f"{p} is {size >> 20} MiB: not a spoken command")
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise AudioError(f"cannot read {p}: {exc.strerror or exc}") from None
    try:
        return read_wav(data)
    except AudioError as exc:
        raise AudioError(f"{p}: {exc}") from None
