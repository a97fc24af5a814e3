"""Digit landmark stickers: the texture the simulator lays on the floor and the detector learns.

A sticker is a white square with a black digit and an underline bar under it, as real landmark
signs have, so that 6 and 9 differ under any rotation. In the sticker's own frame the digit is
upright when the sticker's yaw is 0 (its "up" points along the sticker frame's +y).
"""

from __future__ import annotations

from functools import cache

import cv2
import numpy as np

from multibot.domain.landmarks import DIGITS


@cache
def sticker_texture(number: int, size_px: int = 128) -> np.ndarray:
    """The sticker for ``number`` as a BGR uint8 image, digit upright, ``size_px`` square."""
    if number not in DIGITS:
        raise ValueError(f"no sticker for {number!r}: digits are 1-9")
    img = np.full((size_px, size_px, 3), 255, np.uint8)
    border = max(2, size_px // 32)
    cv2.rectangle(img, (0, 0), (size_px - 1, size_px - 1), (0, 0, 0), border)
    text = str(number)
    font = cv2.FONT_HERSHEY_SIMPLEX
    thickness = max(2, size_px // 14)
    scale = size_px / 40.0
    (tw, th), _ = cv2.getTextSize(text, font, scale, thickness)
    x = (size_px - tw) // 2
    y = int(size_px * 0.68)
    cv2.putText(img, text, (x, y), font, scale, (0, 0, 0), thickness, cv2.LINE_AA)
    bar_y = int(size_px * 0.80)
    bar_h = max(2, size_px // 16)
    cv2.rectangle(img, (int(size_px * 0.3), bar_y), (int(size_px * 0.7), bar_y + bar_h),
                  (0, 0, 0), -1)
    img.setflags(write=False)
    return img
