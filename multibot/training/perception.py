"""Train the digit classifier on simulator-rendered crops and export it to ONNX (training only).

A small LeNet-style CNN (LeCun et al. 1998): three 3x3 conv + batch-norm + ReLU + max-pool
stages (16, 32, 64 channels) on a 32 x 32 grey crop, then two dense layers to 37 classes
(background, 9 digits x 4 rotations; ``detector.class_index``). Adam, cross-entropy, seeded.
Each batch is augmented by random 90 deg turns (the label's rotation turns with it), contrast
and noise. torch is imported here only: the detector runs the exported model in onnxruntime.
"""

from __future__ import annotations

import json
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from multibot.robots.perception.candidates import CROP, normalise
from multibot.robots.perception.detector import MODEL_PATH, N_CLASSES
from multibot.training.dataset import TRAIN_RENDER, build

TRAIN_SEEDS = range(10_000, 10_100)  # worlds used for training (benchmarks use others)
VAL_SEEDS = range(20_000, 20_008)


def _model(torch: Any) -> Any:
    nn = torch.nn

    def stage(cin: int, cout: int) -> list[Any]:
        return [nn.Conv2d(cin, cout, 3, padding=1, bias=False), nn.BatchNorm2d(cout), nn.ReLU(),
                nn.MaxPool2d(2)]

    return nn.Sequential(*stage(1, 16), *stage(16, 32), *stage(32, 64), nn.Flatten(),
                         nn.Dropout(0.2), nn.Linear(64 * (CROP // 8) ** 2, 96), nn.ReLU(),
                         nn.Linear(96, N_CLASSES))


def _turn(torch: Any, x: Any, y: Any, gen: Any) -> tuple[Any, Any]:
    """Turn each crop by a random k x 90 deg CCW; a digit class's rotation becomes r - k."""
    k = torch.randint(0, 4, (len(x),), generator=gen)
    out = x.clone()
    for turns in range(1, 4):
        sel = k == turns
        if sel.any():
            out[sel] = torch.rot90(x[sel], turns, dims=(2, 3))
    digit = (y - 1) // 4
    rot = (y - 1) % 4
    y2 = torch.where(y > 0, 1 + digit * 4 + (rot - k) % 4, y)
    return out, y2


def _accuracy(torch: Any, model: Any, x: np.ndarray, y: np.ndarray) -> dict[str, float]:
    model.eval()
    with torch.no_grad():
        logits = torch.cat([model(torch.from_numpy(x[i:i + 1024])) for i in range(0, len(x),
                                                                                    1024)])
    pred = logits.argmax(1).numpy()
    digit_pred = np.where(pred > 0, (pred - 1) // 4 + 1, 0)
    digit_true = np.where(y > 0, (y - 1) // 4 + 1, 0)
    pos = y > 0
    return {"class_accuracy": float((pred == y).mean()),
            "digit_accuracy": float((digit_pred[pos] == digit_true[pos]).mean()) if pos.any()
            else 0.0,
            "background_accuracy": float((pred[~pos] == 0).mean()) if (~pos).any() else 0.0}


def train(out: Path = MODEL_PATH, *, frames_per_world: int = 40, epochs: int = 10,
          seed: int = 0, threads: int = 1, train_seeds: range = TRAIN_SEEDS,
          val_seeds: range = VAL_SEEDS, log: Callable[[str], None] = print) -> dict[str, Any]:
    """Render, train, export ``out`` (ONNX) and ``out.json`` (metadata); returns the metadata."""
    import torch

    torch.manual_seed(seed)
    torch.set_num_threads(threads)
    t0 = time.perf_counter()
    train_set = build(train_seeds, frames_per_world, seed)
    val_set = build(val_seeds, frames_per_world, seed + 1)
    xs, ys = train_set.arrays()
    xv, yv = val_set.arrays()
    x_train, x_val = normalise(xs), normalise(xv)
    log(f"data: {len(xs)} train crops {train_set.kinds}, {len(xv)} val crops, "
        f"{time.perf_counter() - t0:.0f} s")
    model = _model(torch)
    opt = torch.optim.Adam(model.parameters(), lr=2e-3, weight_decay=1e-4)
    steps = epochs * ((len(xs) + 255) // 256)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=3e-3, total_steps=steps)
    gen = torch.Generator().manual_seed(seed)
    xt, yt = torch.from_numpy(x_train), torch.from_numpy(ys)
    loss_fn = torch.nn.CrossEntropyLoss()
    for epoch in range(epochs):
        model.train()
        perm = torch.randperm(len(xt), generator=gen)
        total = 0.0
        for i in range(0, len(xt), 256):
            idx = perm[i:i + 256]
            xb, yb = _turn(torch, xt[idx], yt[idx], gen)
            gain = 0.7 + 0.3 * torch.rand(len(xb), 1, 1, 1, generator=gen)
            xb = (xb * gain + 0.05 * torch.randn(xb.shape, generator=gen)).clamp(-1, 1)
            loss = loss_fn(model(xb), yb)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += loss.item() * len(idx)
        acc = _accuracy(torch, model, x_val, yv)
        log(f"epoch {epoch + 1}/{epochs}: loss {total / len(xt):.4f} val {acc} "
            f"{time.perf_counter() - t0:.0f} s")
    model.eval()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        torch.onnx.export(model, (torch.zeros(1, 1, CROP, CROP),), str(out), dynamo=False,
                          opset_version=17, input_names=["crops"], output_names=["logits"],
                          dynamic_axes={"crops": {0: "n"}, "logits": {0: "n"}})
    meta = {"classes": "0 background; 1 + (digit - 1) * 4 + rotation",
            "crop": CROP, "train_worlds": [train_seeds.start, train_seeds.stop],
            "val_worlds": [val_seeds.start, val_seeds.stop], "frames_per_world": frames_per_world,
            "epochs": epochs, "seed": seed, "render": TRAIN_RENDER,
            "train_crops": len(xs), "kinds": train_set.kinds,
            "val": _accuracy(torch, model, x_val, yv), "torch": torch.__version__,
            "seconds": round(time.perf_counter() - t0, 1),
            "command": "multibot train perception"}
    out.with_suffix(".json").write_text(json.dumps(meta, indent=2) + "\n")
    return meta
