"""``multibot bench perception`` and ``multibot train perception``: the digit-landmark detector."""

from __future__ import annotations

import argparse
import json
import os
import sys

from multibot.commands.args import integer, seed


def _bench(args: argparse.Namespace) -> int:
    from multibot.bench.perception import run_bench

    report = run_bench(frames=args.frames, seed=args.seed, model_path=args.model)
    if args.json:
        print(json.dumps(report, sort_keys=True))
        return 0
    print(f"digit detector on {report['frames']} sim frames (worlds {report['worlds']}, "
          f"not used in training)")
    print(f"  precision {report['precision']:.4f}  recall {report['recall']:.4f}  "
          f"({report['true_positives']} found, {report['false_positives']} false, "
          f"{report['missed']} missed of {report['stickers']} stickers in full view)")
    wp = report["with_pose"]
    print(f"  with the pose (floor-square check): precision {wp['precision']:.4f}  "
          f"recall {wp['recall']:.4f}  ({wp['false_positives']} false)")
    print("  recall by altitude: " + ", ".join(f"{k} m {v:.3f}" for k, v in
                                                  report["recall_by_altitude"].items()))
    print("  recall by digit: " + ", ".join(f"{k}: {v:.3f}" for k, v in
                                               report["recall_by_digit"].items()))
    print(f"  6/9 confusions: {report['six_nine_confusions']}  "
          f"wrong digits: {report['confusion'] or 'none'}")
    loc = report["localisation_m"]
    print(f"  localisation error [m]: mean {loc['mean']:.3f}  p95 {loc['p95']:.3f}  "
          f"max {loc['max']:.3f}")
    ms = report["ms_per_frame"]
    print(f"  time per 640x480 frame [ms]: mean {ms['mean']:.2f}  p95 {ms['p95']:.2f} wall, "
          f"{report['cpu_ms_per_frame']:.2f} CPU (one thread)")
    return 0


def _train(args: argparse.Namespace) -> int:
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    try:
        import torch  # noqa: F401
    except ImportError:
        print("training needs torch: pip install 'torch==2.13.0' 'onnx==1.23.2' "
              "(or make train-perception)", file=sys.stderr)
        return 2
    from multibot.robots.perception.detector import MODEL_PATH
    from multibot.training.perception import train

    meta = train(args.out or MODEL_PATH, frames_per_world=args.frames_per_world,
                 epochs=args.epochs, seed=args.seed, threads=args.threads,
                 log=lambda line: print(line, flush=True))
    print(json.dumps(meta, indent=2))
    return 0


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    b = bench.add_parser("perception", help="digit detector: precision, recall, ms per frame")
    b.add_argument("--frames", type=integer(1, 1_000_000, "frames"),
                   default=400, help="frames to render (default 400)")
    b.add_argument("--seed", type=seed, default=0, help="seed of poses and worlds")
    b.add_argument("--model", default=None, help="ONNX model (default: the packaged one)")
    b.add_argument("--json", action="store_true", help="one JSON object")
    b.set_defaults(func=_bench)
    t = train.add_parser("perception", help="retrain multibot/data/digits.onnx (needs torch)")
    t.add_argument("--frames-per-world", type=integer(1, 100_000, "frames"), default=40)
    t.add_argument("--epochs", type=integer(1, 1000, "epochs"), default=10)
    t.add_argument("--seed", type=seed, default=0)
    t.add_argument("--threads", type=integer(1, 64, "threads"), default=1)
    t.add_argument("--out", default=None, help="where to write the model")
    t.set_defaults(func=_train)
