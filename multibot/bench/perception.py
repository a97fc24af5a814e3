"""Benchmark of the digit detector on simulator frames from worlds not used in training (grey,
as the simulator gives them to the robot layer).

Scoring: a detection lies on a sticker when its centre is within 0.3 sticker sizes of the
sticker's projected centre. A detection is a true positive when the digit is right, a false
positive when the digit is wrong or there is no sticker. Recall counts the stickers wholly in
view and not hidden by a box; a right detection of a partly hidden sticker is neither. Each
detection is placed on the floor with ``pixel_to_floor`` from the true pose and compared with
the sticker's position. ``with_pose`` scores the detections that also pass
``on_floor_square`` (the frame's pose known, as the UAV knows it).
"""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from multibot.robots.camera import pixel_to_floor
from multibot.robots.perception.detector import DigitDetector, on_floor_square
from multibot.training.frames import match, render_frames

FRAMES_PER_WORLD = 16
ALTITUDE_BINS = ((1.5, 4.0), (4.0, 6.0), (6.0, 8.0), (8.0, 9.5), (9.5, 11.0))


def run_bench(frames: int = 400, seed: int = 0, model_path: str | Path | None = None
              ) -> dict[str, Any]:
    """Detect on ``frames`` rendered frames over worlds 0, 1, ...; returns the figures."""
    from multibot.robots.camera import default_camera_info

    info = default_camera_info()
    detector = DigitDetector(model_path)
    n_worlds = max(1, math.ceil(frames / FRAMES_PER_WORLD))
    rng = np.random.default_rng(seed)
    tp = fp = stickers = found = 0
    posed_tp = posed_fp = posed_found = 0  # detections that also pass the floor-square check
    confusion: dict[str, int] = {}
    by_alt = {b: [0, 0] for b in ALTITUDE_BINS}
    by_digit = {n: [0, 0] for n in range(1, 10)}
    errors: list[float] = []
    times: list[float] = []
    cpu: list[float] = []  # process CPU time: less sensitive to a loaded machine than wall time
    done = 0
    for frame in render_frames(range(n_worlds), FRAMES_PER_WORLD, rng, info, colour=False):
        if done >= frames:
            break
        done += 1
        t0, c0 = time.perf_counter(), time.process_time()
        dets = detector.detect(frame.image)
        times.append((time.perf_counter() - t0) * 1000)
        cpu.append((time.process_time() - c0) * 1000)
        hit: set[int] = set()
        posed = [d for d in dets if on_floor_square(d, info, frame.pose)]
        for det in posed:
            vis = match(det.u, det.v, det.size_px, frame.visible)
            if vis is not None and vis.mark.number == det.number:
                posed_tp += 1
                if vis.full:
                    posed_found += 1
            else:
                posed_fp += 1
        for det in dets:
            vis = match(det.u, det.v, det.size_px, frame.visible)
            if vis is None:
                fp += 1
                confusion[f"none->{det.number}"] = confusion.get(f"none->{det.number}", 0) + 1
            elif vis.mark.number != det.number:
                fp += 1
                key = f"{vis.mark.number}->{det.number}"
                confusion[key] = confusion.get(key, 0) + 1
            else:
                tp += 1
                hit.add(vis.mark.number)
                x, y = pixel_to_floor(det.u, det.v, info, frame.pose)
                errors.append(math.hypot(x - vis.mark.x, y - vis.mark.y))
        for vis in frame.visible:
            if not vis.full:
                continue
            stickers += 1
            ok = vis.mark.number in hit
            found += ok
            by_digit[vis.mark.number][0] += ok
            by_digit[vis.mark.number][1] += 1
            for lo, hi in ALTITUDE_BINS:
                if lo <= frame.pose.z < hi:
                    by_alt[(lo, hi)][0] += ok
                    by_alt[(lo, hi)][1] += 1
    err = np.asarray(errors) if errors else np.zeros(1)
    ms = np.asarray(times) if times else np.zeros(1)
    return {
        "frames": done, "worlds": f"0-{n_worlds - 1}", "seed": seed,
        "stickers": stickers, "true_positives": tp, "false_positives": fp,
        "missed": stickers - found,
        "precision": tp / (tp + fp) if tp + fp else 1.0,
        "recall": found / stickers if stickers else 0.0,
        "recall_by_altitude": {f"{lo:g}-{hi:g}": (k / n if n else 0.0)
                               for (lo, hi), (k, n) in by_alt.items()},
        "recall_by_digit": {str(n): (k / m if m else 0.0) for n, (k, m) in by_digit.items()},
        "confusion": confusion,
        "with_pose": {"precision": posed_tp / (posed_tp + posed_fp) if posed_tp + posed_fp
                      else 1.0, "recall": posed_found / stickers if stickers else 0.0,
                      "false_positives": posed_fp},
        "six_nine_confusions": confusion.get("6->9", 0) + confusion.get("9->6", 0),
        "localisation_m": {"mean": float(err.mean()), "p95": float(np.percentile(err, 95)),
                           "max": float(err.max())},
        "ms_per_frame": {"mean": float(ms.mean()), "p95": float(np.percentile(ms, 95))},
        "cpu_ms_per_frame": float(np.mean(cpu)) if cpu else 0.0,
        "model": detector.metadata.get("command", "unknown"),
    }
