"""WAV files in every common encoding to 16 kHz mono; anything else refused in one line."""

import struct
import wave

import numpy as np
import pytest

from multibot.voice.audio import SAMPLE_RATE, AudioError, load_wav, read_wav


def _tone(rate, seconds=0.5, freq=440.0):
    t = np.arange(int(rate * seconds)) / rate
    return 0.5 * np.sin(2 * np.pi * freq * t)


def _wav(x, rate, width=2, channels=1):
    frames = np.repeat(x[:, None], channels, axis=1)
    if width == 1:
        data = np.round(frames * 127 + 128).astype(np.uint8).tobytes()
    elif width == 2:
        data = np.round(frames * 32767).astype("<i2").tobytes()
    elif width == 3:
        v = np.round(frames * (2 ** 23 - 1)).astype("<i4").tobytes()
        data = b"".join(v[i:i + 3] for i in range(0, len(v), 4))
    else:
        data = np.round(frames * (2 ** 31 - 1)).astype("<i4").tobytes()
    import io

    buf = io.BytesIO()
    with wave.open(buf, "wb") as w:
        w.setnchannels(channels)
        w.setsampwidth(width)
        w.setframerate(rate)
        w.writeframes(data)
    return buf.getvalue()


def _float_wav(x, rate):
    data = x.astype("<f4").tobytes()
    fmt = struct.pack("<HHIIHH", 3, 1, rate, rate * 4, 4, 32)
    return (b"RIFF" + struct.pack("<I", 4 + 8 + len(fmt) + 8 + len(data)) + b"WAVE"
            + b"fmt " + struct.pack("<I", len(fmt)) + fmt + b"data"
            + struct.pack("<I", len(data)) + data)


@pytest.mark.parametrize("rate,width,channels", [(16000, 2, 1), (44100, 2, 2), (48000, 1, 1),
                                                  (22050, 3, 1), (8000, 4, 2)])
def test_pcm_wavs_become_16k_mono_with_the_same_tone(rate, width, channels):
    audio = read_wav(_wav(_tone(rate), rate, width, channels))
    assert audio.samples.dtype == np.int16
    assert audio.seconds == pytest.approx(0.5, abs=0.01)
    spectrum = np.abs(np.fft.rfft(audio.samples.astype(float)))
    peak = np.argmax(spectrum) * SAMPLE_RATE / len(audio.samples)
    assert peak == pytest.approx(440.0, abs=5.0)
    assert np.max(np.abs(audio.samples)) == pytest.approx(0.5 * 32767, rel=0.05)


def test_float_wav_which_the_wave_module_refuses_is_read():
    audio = read_wav(_float_wav(_tone(48000), 48000))
    assert audio.seconds == pytest.approx(0.5, abs=0.01)
    assert read_wav(audio.to_wav()).samples.tolist() == audio.samples.tolist()  # round trip


@pytest.mark.parametrize("data,why", [
    (b"", "not a WAV"), (b"ID3\x03\x00 an mp3", "not a WAV"),
    (b"RIFF\x00\x00\x00\x00WAVE", "broken"),
    (b"RIFF\x24\x00\x00\x00WAVEfmt \x10\x00\x00\x00" + b"\x00" * 16 + b"data\x00\x00\x00\x00",
     "not a recording"),
])
def test_what_is_not_a_usable_wav_is_refused(data, why):
    with pytest.raises(AudioError, match=why):
        read_wav(data)


def test_empty_and_overlong_recordings_are_refused():
    with pytest.raises(AudioError, match="empty"):
        read_wav(_wav(_tone(16000, 0.02), 16000))
    with pytest.raises(AudioError, match="at most 30 s"):
        read_wav(_wav(np.zeros(16000 * 31), 16000))


def test_load_wav_names_the_file_in_one_line(tmp_path):
    with pytest.raises(AudioError, match="no such file"):
        load_wav(tmp_path / "missing.wav")
    text = tmp_path / "notes.wav"
    text.write_text("hello")
    with pytest.raises(AudioError) as err:
        load_wav(text)
    assert str(text) in str(err.value) and "\n" not in str(err.value)
    with pytest.raises(AudioError, match="no such file"):
        load_wav(tmp_path)  # a folder
