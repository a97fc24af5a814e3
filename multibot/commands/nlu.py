"""``multibot bench nlu`` and ``multibot train nlu`` (command understanding)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from multibot.bench.sets import OPTIONAL_SETS, SETS
from multibot.commands.args import integer, seed


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    b = bench.add_parser("nlu", help="task-code accuracy and latency of language backends")
    b.add_argument("--backend", action="append", metavar="NAME",
                   help="backend to measure, NAME[:KEY=VALUE,...] (repeatable; "
                        "default: tuned, similarity)")
    b.add_argument("--set", action="append",
                   choices=(*SETS, *OPTIONAL_SETS, "all"),
                   help=f"command set(s) to measure (repeatable; default: all of "
                        f"{', '.join(SETS)})")
    b.add_argument("--file", metavar="FILE.jsonl", help="measure this command set instead")
    b.add_argument("--limit", type=integer(1, 1_000_000, "commands"), metavar="N",
                   help="N commands of each set, spread evenly over it")
    b.add_argument("--json", metavar="FILE", default="results/nlu.json",
                   help="write the figures here (default: results/nlu.json)")
    b.add_argument("--plot", metavar="FILE.png", help="also draw accuracy per category")
    b.add_argument("--failures", action="store_true", help="print every failed command")
    b.add_argument("--quiet", action="store_true", help="no progress lines")
    b.add_argument("--garbage", type=int, metavar="N",
                   help="also plan N lines of random bytes / ASCII and count the plans with tasks")
    b.set_defaults(func=bench_nlu)

    t = train.add_parser("nlu", help="reproduce the clause classifier and the dev set (seeded)")
    t.add_argument("--seed", type=seed, default=0)
    t.add_argument("--per-label", type=integer(1, 1_000_000, "clauses"), default=1000, metavar="N",
                   help="generated clauses per class (default 1000)")
    t.add_argument("--out", metavar="FILE.npz", help="where to write the classifier")
    t.add_argument("--dev-seed", type=seed, default=1, help="seed of the generated dev set")
    t.add_argument("--no-dev", action="store_true", help="do not rewrite dev.jsonl")
    t.set_defaults(func=train_nlu)


def bench_nlu(args: argparse.Namespace) -> int:
    from multibot.bench import nlu

    backends = args.backend or ["tuned", "similarity"]
    chosen = args.set or ["all"]
    sets = [args.file] if args.file else (list(SETS) if "all" in chosen else chosen)

    def progress(line: str) -> None:
        if not args.quiet:
            print(line, file=sys.stderr, flush=True)

    result = nlu.run(backends, sets, limit=args.limit, progress=progress)
    print(nlu.table(result))
    if args.garbage:
        result["garbage"] = {}
        for name in backends:
            g = nlu.garbage(name, args.garbage)
            result["garbage"][name] = g
            print(f"random lines: {name}: {g['moved']} of {g['n']} gave a plan with tasks")
    if args.failures:
        for name, res in result["backends"].items():
            for set_name, s in res.get("sets", {}).items():
                for f in s["failures"]:
                    print(f"[{name}/{set_name}] {f['command']}\n    expected {f['expected']}"
                          f"\n    got      {f['got']} {f['error'] or ''}")
    if args.json:
        path = Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(result, indent=1, ensure_ascii=False), encoding="utf-8")
        print(f"figures written to {path}", file=sys.stderr)
    if args.plot:
        nlu.plot(result, args.plot)
        print(f"plot written to {args.plot}", file=sys.stderr)
    return 0 if all("error" not in r for r in result["backends"].values()) else 1


def train_nlu(args: argparse.Namespace) -> int:
    from multibot.domain.competency import default_library
    from multibot.nlu.compose import dev_records
    from multibot.nlu.intent import DEFAULT_PATH
    from multibot.nlu.train import train

    library = default_library()
    if not args.no_dev:
        from multibot.bench.sets import set_path

        path = set_path("dev")
        records = dev_records(library, seed=args.dev_seed)
        with path.open("w", encoding="utf-8") as f:
            for rec in records:
                f.write(json.dumps(rec, ensure_ascii=False) + "\n")
        print(f"dev set: {len(records)} commands -> {path}")
    summary = train(args.out or DEFAULT_PATH, seed=args.seed, per_label=args.per_label,
                    library=library)
    print(json.dumps(summary, indent=1))
    return 0
