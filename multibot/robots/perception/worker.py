"""Digit detection in its own thread (paper §2.2.2: the UAV runs recognition on its camera stream).

A single worker thread owns the detector and consumes camera frames from a queue; ``submit``
returns a :class:`~concurrent.futures.Future` for that frame's detections.

Determinism: headless runs (``sync=True``, the default) wait for each submitted frame's result
before the next control step, so the same seed gives the same mission whatever the machine's
speed. In real-time mode (``sync=False``, operator interfaces) the mission keeps flying and reads
the results as they complete; frames that queue up behind a slow detector are dropped, newest
kept, as a camera driver would.
"""

from __future__ import annotations

import inspect
import queue
import threading
from concurrent.futures import Future
from typing import Any

from multibot.robots.interface import CameraImage

_STOP = object()


def _takes_pose(detector: Any) -> bool:
    """Whether ``detector.detect`` accepts ``(image, info, pose)``."""
    try:
        params = inspect.signature(detector.detect).parameters.values()
    except (TypeError, ValueError):
        return False
    if any(p.kind is inspect.Parameter.VAR_POSITIONAL for p in params):
        return True
    positional = [p for p in params if p.kind in (inspect.Parameter.POSITIONAL_ONLY,
                                                  inspect.Parameter.POSITIONAL_OR_KEYWORD)]
    return len(positional) >= 3


class DetectionWorker:
    """Runs ``detector.detect(frame.grey, frame.info, frame.pose)`` on a dedicated thread (the
    grey frame: the detector reads luma, and a simulated frame is rendered in grey).

    With the frame's camera model and pose the detector also checks that a detection's outline
    is a sticker-sized square on the floor (rejects fragments of stickers a box hides); a
    detector whose ``detect`` takes the image only is called with the image only."""

    def __init__(self, detector: Any, *, max_pending: int = 2) -> None:
        self.detector = detector
        self._with_pose = _takes_pose(detector)
        self._queue: queue.Queue[Any] = queue.Queue()
        self._max_pending = max_pending
        self._thread = threading.Thread(target=self._loop, name="digit-detection", daemon=True)
        self._closed = False
        self._thread.start()

    def submit(self, frame: CameraImage) -> Future[list[Any]]:
        """Queue ``frame``; the future resolves to its detections (or the detector's error)."""
        if self._closed:
            raise RuntimeError("the detection worker is closed")
        fut: Future[list[Any]] = Future()
        while self._queue.qsize() >= self._max_pending:  # drop the oldest waiting frame
            try:
                _old, old_fut = self._queue.get_nowait()
            except queue.Empty:
                break
            old_fut.cancel()
        self._queue.put((frame, fut))
        return fut

    def _loop(self) -> None:
        while True:
            item = self._queue.get()
            if item is _STOP:
                return
            frame, fut = item
            if not fut.set_running_or_notify_cancel():
                continue
            try:
                if self._with_pose:
                    dets = self.detector.detect(frame.grey, frame.info, frame.pose)
                else:
                    dets = self.detector.detect(frame.grey)
                fut.set_result(list(dets))
            except Exception as exc:  # handed to the waiting mission
                fut.set_exception(exc)

    def close(self) -> None:
        if not self._closed:
            self._closed = True
            self._queue.put(_STOP)
            self._thread.join(timeout=5.0)
