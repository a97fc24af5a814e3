"""The digit-landmark detector: sticker candidates classified by a small CNN in onnxruntime.

Front end as in ArUco (``candidates``): bright convex quads, perspective-rectified to a 32 x 32
crop. A small convolutional network (LeCun et al., "Gradient-based learning applied to document
recognition", Proc. IEEE 86(11), 1998) trained here on crops of simulator-rendered frames
(``multibot train perception``) gives one of 37 classes: background, or one of nine digits in
one of four crop rotations. The rotation is read from the sticker's underline bar, which tells 6
from 9 under any rotation. Inference needs only numpy, OpenCV and onnxruntime.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from multibot.domain.landmarks import STICKER_SIZE
from multibot.robots.camera import pixels_to_plane
from multibot.robots.interface import CameraInfo, Pose
from multibot.robots.perception.candidates import (
    CROP,
    Candidate,
    crop_homography,
    find_candidates,
    normalise,
    rectify,
)

MODEL_PATH = Path(__file__).resolve().parents[2] / "data" / "digits.onnx"
N_CLASSES = 37  # background + 9 digits x 4 rotations
MIN_CONFIDENCE = 0.9  # summed softmax probability of the best digit


def class_index(number: int, rotation: int) -> int:
    """Class of digit ``number`` whose crop must be turned ``rotation`` x 90 deg CCW to read it."""
    return 1 + (number - 1) * 4 + rotation % 4


def class_digit(index: int) -> tuple[int, int]:
    """(digit, rotation) of a class index; digit 0 is background."""
    if index == 0:
        return 0, 0
    return (index - 1) // 4 + 1, (index - 1) % 4


@dataclass(frozen=True, slots=True)
class Detection:
    """A digit sticker in an image.

    ``u``, ``v`` [px] are the sticker's centre, ``size_px`` the square root of its area in the
    image, ``yaw_image`` [rad] the direction of the digit's "up" in the image, counter-clockwise
    from the image's +u axis with the image's top as +90 deg, and ``corners`` (4, 2) [px] its
    outline, clockwise on screen.
    """

    number: int
    confidence: float
    u: float
    v: float
    size_px: float
    yaw_image: float
    corners: tuple[tuple[float, float], ...]


def up_direction(candidate: Candidate, rotation: int) -> float:
    """``yaw_image`` [rad] of a candidate whose crop has ``rotation`` (see ``class_index``)."""
    theta = rotation * math.pi / 2  # clockwise from the crop's up
    c = (CROP - 1) / 2
    pts = np.array([[[c, c], [c + math.sin(theta) * 8, c - math.cos(theta) * 8]]], np.float32)
    inv = np.linalg.inv(crop_homography(candidate))
    (a, b) = cv2.perspectiveTransform(pts.astype(np.float64), inv)[0]
    return math.atan2(-(b[1] - a[1]), b[0] - a[0])


def softmax(logits: np.ndarray) -> np.ndarray:
    z = logits - logits.max(axis=1, keepdims=True)
    e = np.exp(z)
    return e / e.sum(axis=1, keepdims=True)


class DigitDetector:
    """Finds digit stickers 1-9 in a BGR camera frame (``detect``)."""

    def __init__(self, model_path: str | Path | None = None, *,
                 min_confidence: float = MIN_CONFIDENCE, threads: int = 1) -> None:
        import onnxruntime as ort

        path = Path(model_path) if model_path is not None else MODEL_PATH
        if not path.is_file():
            raise FileNotFoundError(f"no digit model at {path}: run `multibot train perception`")
        options = ort.SessionOptions()
        options.intra_op_num_threads = threads
        options.inter_op_num_threads = 1
        options.log_severity_level = 3
        self._session = ort.InferenceSession(str(path), options,
                                             providers=["CPUExecutionProvider"])
        self._input = self._session.get_inputs()[0].name
        self.min_confidence = float(min_confidence)
        meta = path.with_suffix(".json")
        self.metadata = json.loads(meta.read_text()) if meta.is_file() else {}

    def classify(self, crops: np.ndarray) -> np.ndarray:
        """Class probabilities (n, 37) of rectified uint8 crops (n, 32, 32)."""
        if len(crops) == 0:
            return np.zeros((0, N_CLASSES), np.float32)
        logits = self._session.run(None, {self._input: normalise(crops)})[0]
        return softmax(logits.astype(np.float64))

    def detect(self, image: np.ndarray, info: CameraInfo | None = None,
               pose: Pose | None = None) -> list[Detection]:
        """The digit stickers in ``image`` (BGR uint8, or grey), most confident first.

        Given the frame's camera ``info`` and ``pose``, detections whose outline is not a sticker
        sized square on the floor (``on_floor_square``) are dropped too.
        """
        if image.ndim not in (2, 3) or image.dtype != np.uint8:
            raise ValueError("expected a uint8 grey or BGR image")
        gray = image if image.ndim == 2 else cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
        cands = find_candidates(gray)
        if not cands:
            return []
        probs = self.classify(np.stack([rectify(gray, c) for c in cands]))
        digit_probs = probs[:, 1:].reshape(len(cands), 9, 4)
        per_digit = digit_probs.sum(axis=2)
        found: list[Detection] = []
        for i in np.argsort(-per_digit.max(axis=1)):
            d = int(per_digit[i].argmax())
            conf = float(per_digit[i, d])
            if conf < self.min_confidence:
                continue
            cand = cands[i]
            u, v = cand.centre
            size = cand.size_px
            if any(math.hypot(u - o.u, v - o.v) < 0.5 * max(size, o.size_px) for o in found):
                continue  # the same sticker seen at another threshold
            rotation = int(digit_probs[i, d].argmax())
            det = Detection(d + 1, conf, u, v, size, up_direction(cand, rotation),
                            tuple((float(x), float(y)) for x, y in cand.corners))
            if info is not None and pose is not None and not on_floor_square(det, info, pose):
                continue
            found.append(det)
        return found


def on_floor_square(det: Detection, info: CameraInfo, pose: Pose, side: float = STICKER_SIZE,
                    tolerance: float = 0.25) -> bool:
    """Whether the detection's outline, back-projected on the floor, is a square of ``side`` [m]
    within ``tolerance`` (relative): a fragment of a half-hidden sticker is not."""
    corners = np.asarray(det.corners, float)
    floor = pixels_to_plane(corners[:, 0], corners[:, 1], info, pose)
    if not np.isfinite(floor).all():
        return False
    sides = np.linalg.norm(floor - np.roll(floor, -1, axis=0), axis=1)
    diagonals = np.linalg.norm(floor[:2] - floor[2:], axis=1)
    return bool(np.all(np.abs(sides / side - 1.0) < tolerance)
                and np.all(np.abs(diagonals / (side * math.sqrt(2)) - 1.0) < tolerance))
