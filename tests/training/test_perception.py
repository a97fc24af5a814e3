"""Crops for training, labels, and (where torch is installed) a tiny training run to ONNX."""

import json

import cv2
import numpy as np
import pytest

from multibot.robots.perception.candidates import Candidate, order_clockwise, rectify
from multibot.robots.perception.detector import (
    N_CLASSES,
    DigitDetector,
    class_digit,
    class_index,
)
from multibot.sim.stickers import sticker_texture
from multibot.training.dataset import build


def test_class_index_round_trip():
    seen = {class_index(n, r) for n in range(1, 10) for r in range(4)}
    assert seen == set(range(1, N_CLASSES))
    assert all(class_digit(class_index(n, r)) == (n, r) for n in range(1, 10) for r in range(4))
    assert class_digit(0) == (0, 0)


def test_quad_corners_are_ordered_clockwise_so_crops_are_never_mirrored():
    tex = sticker_texture(7, 64)
    img = np.full((100, 100), 120, np.uint8)
    img[18:82, 18:82] = tex[:, :, 0]
    ccw = np.array([[18, 18], [18, 81], [81, 81], [81, 18]], float)  # counter-clockwise
    crop = rectify(img, Candidate(order_clockwise(ccw))).astype(float)
    upright = cv2.resize(tex[:, :, 0], (28, 28), interpolation=cv2.INTER_AREA).astype(float)
    inner = crop[2:30, 2:30]
    # the top-most corner comes first: the 7 reads upright, not transposed (mirrored)
    assert np.corrcoef(inner.ravel(), upright.ravel())[0, 1] > 0.9
    assert np.corrcoef(inner.ravel(), upright.T.ravel())[0, 1] < 0.7


def test_training_crops_are_labelled_with_their_rotation():
    crops = build(range(777, 778), 6, seed=1)
    x, y = crops.arrays()
    assert crops.kinds["candidate_digit"] > 0 and crops.kinds["random_background"] > 0
    assert x.shape[1:] == (32, 32) and len(x) == len(y)
    digits = y[y > 0]
    assert len({class_digit(int(c))[1] for c in digits}) >= 2  # several rotations seen


@pytest.mark.slow
def test_tiny_training_run_exports_an_onnx_model(tmp_path):
    pytest.importorskip("torch")
    pytest.importorskip("onnx")  # both come with the [train] extra
    from multibot.training.perception import train

    out = tmp_path / "tiny.onnx"
    meta = train(out, frames_per_world=4, epochs=1, train_seeds=range(900, 902),
                 val_seeds=range(903, 904), log=lambda _: None)
    assert out.is_file() and out.stat().st_size < 5_000_000
    assert json.loads(out.with_suffix(".json").read_text())["epochs"] == 1
    probs = DigitDetector(out).classify(np.zeros((3, 32, 32), np.uint8))
    assert probs.shape == (3, N_CLASSES)
    np.testing.assert_allclose(probs.sum(axis=1), 1.0, atol=1e-5)
    assert meta["train_crops"] > 0
