"""Perception: the UAV's digit-landmark detector (camera model: multibot/robots/camera.py).

``DigitDetector().detect(image)`` finds digit stickers in a camera frame (onnxruntime, the
committed model ``multibot/data/digits.onnx``); ``pixel_to_floor`` places a pixel on the floor.
"""

from multibot.robots.camera import pixel_to_floor
from multibot.robots.perception.detector import Detection, DigitDetector

__all__ = ["Detection", "DigitDetector", "pixel_to_floor"]
