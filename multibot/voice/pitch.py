"""The speaker's voice pitch, to pick the recogniser's frequency warp (vocal tract length).

pocketsphinx's en-US acoustic model was trained mostly on men's voices; a higher voice (a
shorter vocal tract: formants higher up) is heard better when its spectrum is squeezed before
decoding. The median fundamental frequency of the voiced frames tells the two apart: men speak
at about 85-155 Hz, women and children at about 165-255 Hz and above.
"""

from __future__ import annotations

import numpy as np

from multibot.voice.audio import SAMPLE_RATE, Audio

FRAME_S, HOP_S = 0.04, 0.02  # [s] analysis window and step
LOWEST_HZ, HIGHEST_HZ = 70.0, 400.0  # the pitch range searched
VOICED_CORRELATION = 0.5  # normalised autocorrelation peak of a voiced frame


def median_pitch(audio: Audio) -> float | None:
    """Median fundamental frequency [Hz] of the loudest half of the frames that are voiced
    (autocorrelation peak over ``VOICED_CORRELATION``), or None when none is."""
    x = audio.samples.astype(np.float64)
    n, hop = int(FRAME_S * SAMPLE_RATE), int(HOP_S * SAMPLE_RATE)
    if len(x) < n:
        return None
    frames = np.lib.stride_tricks.sliding_window_view(x, n)[::hop]
    frames = frames - frames.mean(axis=1, keepdims=True)
    energy = np.sum(frames ** 2, axis=1)
    loud = frames[energy >= np.median(energy)] * np.hanning(n)
    spectrum = np.fft.rfft(loud, 2 * n, axis=1)
    acf = np.fft.irfft(np.abs(spectrum) ** 2, axis=1)[:, :n]
    lo, hi = int(SAMPLE_RATE / HIGHEST_HZ), int(SAMPLE_RATE / LOWEST_HZ)
    with np.errstate(invalid="ignore", divide="ignore"):
        norm = acf[:, lo:hi] / acf[:, :1]
    lag = np.argmax(norm, axis=1)
    peak = norm[np.arange(len(norm)), lag]
    voiced = peak > VOICED_CORRELATION
    if not np.any(voiced):
        return None
    return float(np.median(SAMPLE_RATE / (lag[voiced] + lo)))
