"""``multibot bench voice``: spoken commands (espeak-ng + sox), recognised offline, planned.

    multibot bench voice [--set old|new] [--dev N [--dev-seed S]] [--models library,generic]
                         [--snr 10] [--limit N] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys


def register(commands: argparse._SubParsersAction, bench: argparse._SubParsersAction,
             train: argparse._SubParsersAction) -> None:
    b = bench.add_parser("voice", help="word error rate, plan accuracy and latency of voice "
                         "commands (espeak-ng voices, clean and noisy)")
    b.add_argument("--models", default="library,generic",
                   help="language models to compare (default library,generic)")
    b.add_argument("--snr", type=float, default=10.0, metavar="DB",
                   help="noise condition besides clean speech: pink noise at DB dB SNR")
    b.add_argument("--limit", type=int, default=None, metavar="N",
                   help="only the first N typed commands (a quick look)")
    b.add_argument("--commands", default=None, metavar="FILE",
                   help="typed commands, one a line (default: the packaged frozen set)")
    b.add_argument("--set", default="old", choices=sorted(voice_sets()),
                   help="the frozen spoken set: old (commands.txt, 4 voices, the default) or "
                   "new (commands2.txt, 6 voices)")
    b.add_argument("--dev", type=int, default=None, metavar="N",
                   help="N generated commands of the NLU generator instead (for tuning)")
    b.add_argument("--dev-seed", type=int, default=None, metavar="S",
                   help="the generator's seed for --dev (default 101)")
    b.add_argument("--generic-every", type=int, default=4, metavar="K",
                   help="the generic model (ten times slower) hears every K-th recording")
    b.add_argument("--fit-confidence", action="store_true",
                   help="also fit the confidence model on these rows (use with --dev only)")
    b.add_argument("--json", action="store_true", help="the figures as one JSON object")
    b.set_defaults(func=bench_voice)


def voice_sets() -> tuple[str, ...]:
    from multibot.bench.voice import SETS

    return tuple(SETS)


def bench_voice(args: argparse.Namespace) -> int:
    from multibot.bench import voice

    missing = voice.tools_missing()
    if missing:
        print(f"multibot bench voice: needs {' and '.join(missing)} "
              "(scripts/install-voice-tools.sh)", file=sys.stderr)
        return 2
    name, voices = voice.SETS[args.set]
    if args.dev:
        commands = voice.dev_commands(args.dev, args.dev_seed or voice.DEV_SEED)
    else:
        commands = voice.load_commands(args.commands or voice.commands_path(name))
    commands = commands[:args.limit]
    models = tuple(m.strip() for m in args.models.split(",") if m.strip())
    report = voice.run_benchmark(commands, models=models, snrs=(None, args.snr),
                                 generic_every=max(1, args.generic_every), voices=voices,
                                 progress=lambda line: print(line, file=sys.stderr))
    from multibot.voice.listen import CONFIRM_BELOW, WORD_FLOOR, runs_unasked

    for model, rows in report["rows"].items():
        report.setdefault("confirmations", {})[model] = voice.confirmations(
            rows, lambda r: runs_unasked(r["confidence"], r["lowest_posterior"]))
        report.setdefault("confirmations_before", {})[model] = voice.confirmations(
            rows, lambda r: r["lowest_posterior"] >= voice.OLD_CONFIRM_BELOW)
        if args.fit_confidence:
            report.setdefault("confidence_weights", {})[model] = voice.fit_confidence(rows)
    if args.json:
        print(json.dumps({k: v for k, v in report.items() if k != "rows"} | {
            "failures": {m: [r for r in rows if not r["correct"]]
                         for m, rows in report["rows"].items()}}))
    else:
        print(voice.format_report(report))
        for model, c in report["confirmations"].items():
            print(f"\n{model}: asked below {CONFIRM_BELOW:g} (or a word below {WORD_FLOOR:g}): "
                  f"{c['right_asked'] * 100:.1f} % of "
                  f"{c['right']} right plans; {c['wrong_unasked'] * 100:.1f} % of "
                  f"{c['wrong_that_would_run']} wrong plans that would move robots ran unasked")
            old = report["confirmations_before"][model]
            print(f"{model}: the old rule (lowest posterior < {voice.OLD_CONFIRM_BELOW:g}): "
                  f"{old['right_asked'] * 100:.1f} % asked, {old['wrong_unasked'] * 100:.1f} % "
                  "unasked")
        for model, w in report.get("confidence_weights", {}).items():
            print(f"{model}: fitted confidence weights {list(w)}")
    return 0
