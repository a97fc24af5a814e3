"""``multibot train llm``: fine-tune the local model's LoRA adapter (the ``[train]`` extra)."""

from __future__ import annotations

import argparse
import json
import sys

from multibot.commands.args import integer, seed


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    t = train.add_parser("llm", help="fine-tune the local model (LoRA adapter, seeded)")
    t.add_argument("--seed", type=seed, default=0)
    t.add_argument("--examples", type=integer(10, 1_000_000, "commands"), default=3000,
                   metavar="N", help="generated training commands (default 3000)")
    t.add_argument("--epochs", type=float, default=2.0, help="passes over them (default 2)")
    t.add_argument("--layers", type=integer(1, 30, "blocks"), default=18, metavar="K",
                   help="adapt the top K decoder blocks (default 18)")
    t.add_argument("--minutes", type=float, help="stop the training loop after this long")
    t.add_argument("--threads", type=integer(1, 64, "threads"), default=2,
                   help="torch threads (default 2; the committed adapter was trained with 2)")
    t.add_argument("--out", metavar="FILE.gguf", help="where to write the adapter")
    t.set_defaults(func=train_llm)


def train_llm(args: argparse.Namespace) -> int:
    try:
        import peft  # noqa: F401
        import torch  # noqa: F401
        import transformers  # noqa: F401
    except ImportError as exc:
        print(f"multibot: error: training needs the [train] extra ({exc.name} is missing): "
              "make train-llm", file=sys.stderr)
        return 2
    from multibot.llm.local import DEFAULT_ADAPTER
    from multibot.training.llm import train

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    summary = train(args.out or DEFAULT_ADAPTER, seed=args.seed, examples=args.examples,
                    epochs=args.epochs, layers=args.layers, minutes=args.minutes,
                    threads=args.threads, log=log)
    print(json.dumps(summary, indent=1))
    return 0
