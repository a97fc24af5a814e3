"""``multibot bench nlu``: task-code accuracy and latency of language backends on command sets.

Each command goes through the full ``Planner`` (rule text, backend, preprocessing, task split,
validation), with the conversation memory cleared before every command. A command is correct
when the plan's tasks equal the expected ones exactly: same order, robots, task names and
parameters (numbers within 1e-6); a must-refuse command (no expected tasks) is correct when the
plan has no tasks. Reported per backend and set: accuracy, accuracy per category, refusals,
median / p95 latency per command [ms] after the backend is loaded, and the load time [s]
(``cold_load_s``: a fresh interpreter to a ready planner, imports included; the table's
``load s``).
"""

from __future__ import annotations

import json
import math
import platform
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from multibot.bench.sets import set_path

TOLERANCE = 1e-6
CATEGORIES = ("takeoff", "goToPoint", "searchNum", "goPosition", "goToUavLoc", "goToNum",
              "land", "returnToStart", "hold", "multi", "refuse")


def load_set(name_or_path: str) -> list[dict]:
    """Records ``{"command", "tasks", "category"}`` of a named set or a .jsonl file."""
    path = Path(name_or_path) if name_or_path.endswith(".jsonl") else set_path(name_or_path)
    with path.open(encoding="utf-8") as f:
        return [json.loads(line) for line in f if line.strip()]


def subset(records: list[dict], limit: int | None) -> list[dict]:
    """``limit`` records spread evenly over the set (every k-th), so every category is in it."""
    if not limit or limit >= len(records):
        return records
    step = len(records) / limit
    return [records[int(i * step)] for i in range(limit)]


def _same_value(a: Any, b: Any) -> bool:
    try:
        return math.isclose(float(a), float(b), rel_tol=0.0, abs_tol=TOLERANCE)
    except (TypeError, ValueError):
        return a == b


def tasks_match(expected: list[dict], got: list[dict]) -> bool:
    """Exact task-code match: order, robots, tasks, parameter names and values (1e-6)."""
    if len(expected) != len(got):
        return False
    for e, g in zip(expected, got, strict=True):
        if e["robot"] != g["robot"] or e["task"] != g["task"]:
            return False
        ep, gp = e.get("params") or {}, g.get("params") or {}
        if set(ep) != set(gp) or not all(_same_value(ep[k], gp[k]) for k in ep):
            return False
    return True


FAILURE_CLASSES = ("moved, should refuse", "refused, should act", "steps lost or added",
                   "wrong robot", "wrong task", "wrong value")


def failure_class(expected: list[dict], got: list[dict]) -> str:
    """Which kind of miss a failed command is (the unsafe one first)."""
    if not expected:
        return FAILURE_CLASSES[0]
    if not got:
        return FAILURE_CLASSES[1]
    if len(expected) != len(got):
        return FAILURE_CLASSES[2]
    if any(e["robot"] != g["robot"] for e, g in zip(expected, got, strict=True)):
        return FAILURE_CLASSES[3]
    if any(e["task"] != g["task"] for e, g in zip(expected, got, strict=True)):
        return FAILURE_CLASSES[4]
    return FAILURE_CLASSES[5]


def _percentile(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


def score(records: list[dict], plans: list[dict], latencies: list[float]) -> dict:
    """Figures for one backend on one set; ``plans`` are ``Plan.to_dict()`` outputs."""
    per_cat: dict[str, dict[str, int]] = {}
    failures = []
    correct = refused_ok = must_refuse = 0
    for rec, plan in zip(records, plans, strict=True):
        ok = tasks_match(rec["tasks"], plan["tasks"])
        cat = per_cat.setdefault(rec.get("category", "?"), {"n": 0, "correct": 0})
        cat["n"] += 1
        cat["correct"] += int(ok)
        correct += int(ok)
        if not rec["tasks"]:
            must_refuse += 1
            refused_ok += int(not plan["tasks"])
        if not ok:
            failures.append({"command": rec["command"], "expected": rec["tasks"],
                             "got": plan["tasks"], "error": plan.get("error"),
                             "class": failure_class(rec["tasks"], plan["tasks"])})
    n = len(records)
    return {
        "n": n, "correct": correct, "accuracy": correct / n if n else float("nan"),
        "per_category": {k: {**v, "accuracy": v["correct"] / v["n"]}
                         for k, v in sorted(per_cat.items())},
        "must_refuse": must_refuse, "refused": refused_ok,
        "latency_ms": {"median": _percentile(latencies, 50), "p95": _percentile(latencies, 95),
                       "mean": float(np.mean(latencies)) if latencies else float("nan")},
        "failures": failures,
        "failure_classes": {c: sum(f["class"] == c for f in failures) for c in FAILURE_CLASSES
                            if any(f["class"] == c for f in failures)},
    }


def parse_spec(spec: str) -> tuple[str, dict[str, Any]]:
    """``NAME[:KEY=VALUE,...]`` -> (name, backend options); values are numbers where they can be."""
    name, _, rest = spec.partition(":")
    options: dict[str, Any] = {}
    for item in filter(None, rest.split(",")):
        key, _, value = item.partition("=")
        try:
            options[key] = float(value) if "." in value else int(value)
        except ValueError:
            options[key] = value
    return name, options


_COLD = """
import json, sys, time
t0 = time.perf_counter()
from multibot.core.planner import make_planner
p = make_planner(sys.argv[1], **json.loads(sys.argv[2]))
print(time.perf_counter() - t0)
p.close()
"""


def cold_load_seconds(name: str, options: dict[str, Any]) -> float:
    """Seconds from a fresh interpreter to a ready planner (imports + model load)."""
    try:
        out = subprocess.run([sys.executable, "-c", _COLD, name, json.dumps(options)],
                             capture_output=True, text=True, timeout=600, check=True)
        return float(out.stdout.strip().splitlines()[-1])
    except (subprocess.SubprocessError, ValueError, IndexError):
        return float("nan")


def bench_backend(spec: str, sets: dict[str, list[dict]], *,
                  progress: Callable[[str], None] | None = None) -> dict:
    """Load backend ``spec`` (``NAME[:KEY=VALUE,...]``) once, then plan every command."""
    from multibot.core.planner import make_planner

    name, options = parse_spec(spec)
    t0 = time.perf_counter()
    planner = make_planner(name, **options)
    load_s = time.perf_counter() - t0
    out: dict[str, Any] = {"load_s": load_s, "cold_load_s": cold_load_seconds(name, options),
                           "sets": {}}
    try:
        for set_name, records in sets.items():
            plans, lat = [], []
            cpu: list[float] = []  # CPU time of the process (all threads): fair on a shared machine
            for i, rec in enumerate(records):
                planner.reset()
                t, c = time.perf_counter(), time.process_time()
                plan = planner.plan(rec["command"])
                lat.append((time.perf_counter() - t) * 1000.0)
                cpu.append((time.process_time() - c) * 1000.0)
                plans.append(plan.to_dict())
                if progress and (i + 1) % 25 == 0:
                    progress(f"{name} {set_name}: {i + 1}/{len(records)}")
            out["sets"][set_name] = score(records, plans, lat)
            out["sets"][set_name]["cpu_median_ms"] = float(np.median(cpu)) if cpu else None
            out["sets"][set_name]["cpu_p95_ms"] = float(np.percentile(cpu, 95)) if cpu else None
    finally:
        planner.close()
    return out


def run(backends: list[str], set_names: list[str], *, limit: int | None = None,
        progress: Callable[[str], None] | None = None) -> dict:
    sets = {s: subset(load_set(s), limit) for s in set_names}
    result: dict[str, Any] = {
        "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
        "date": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "limit": limit, "backends": {}}
    for name in backends:
        try:
            result["backends"][name] = bench_backend(name, sets, progress=progress)
        except Exception as exc:  # noqa: BLE001 - a backend that cannot start is reported
            result["backends"][name] = {"error": f"{type(exc).__name__}: {exc}"}
    return result


def table(result: dict) -> str:
    """A plain-text table of the figures."""
    cats = [c for c in CATEGORIES]
    head = (f"{'backend':<16}{'set':<11}{'n':>5}{'acc%':>7}{'refuse':>8}{'med ms':>8}"
            f"{'p95 ms':>8}{'load s':>7}  " + " ".join(f"{c[:7]:>7}" for c in cats))
    lines = [head, "-" * len(head)]
    for name, res in result["backends"].items():
        if "error" in res:
            lines.append(f"{name:<16}error: {res['error']}")
            continue
        for set_name, s in res["sets"].items():
            pc = s["per_category"]
            cells = " ".join(f"{100 * pc[c]['accuracy']:>7.1f}" if c in pc else f"{'-':>7}"
                             for c in cats)
            lines.append(
                f"{name[:15]:<16}{Path(set_name).stem[:10]:<11}{s['n']:>5}"
                f"{100 * s['accuracy']:>7.1f}"
                f"{s['refused']:>4}/{s['must_refuse']:<3}{s['latency_ms']['median']:>8.1f}"
                f"{s['latency_ms']['p95']:>8.1f}{res['cold_load_s']:>7.2f}  {cells}")
    lines.append("")
    lines.append("remaining failure classes (backend / set: count per class)")
    for name, res in result["backends"].items():
        for set_name, s in res.get("sets", {}).items():
            classes = s.get("failure_classes", {})
            text = ", ".join(f"{c}: {n}" for c, n in classes.items()) or "none"
            lines.append(f"  {name[:15]} / {Path(set_name).stem}: {text}")
    return "\n".join(lines)


def plot(result: dict, path: str | Path) -> None:
    """Grouped bars: accuracy per category for each backend and set (matplotlib, Agg)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    def short(spec: str) -> str:  # "tuned:classifier_path=/tmp/x.npz" -> "tuned[x.npz]"
        name, options = parse_spec(spec)
        vals = ",".join(Path(str(v)).name for v in options.values())
        return f"{name}[{vals}]" if vals else name

    rows = [(f"{short(n)} / {s}", d["per_category"], d["accuracy"])
            for n, r in result["backends"].items() if "sets" in r
            for s, d in r["sets"].items()]
    cats = list(CATEGORIES) + ["all"]
    fig, ax = plt.subplots(figsize=(12, 4.2))
    width = 0.8 / max(1, len(rows))
    for i, (label, pc, acc) in enumerate(rows):
        vals = [100 * pc[c]["accuracy"] if c in pc else 0.0 for c in CATEGORIES] + [100 * acc]
        ax.bar(np.arange(len(cats)) + i * width - 0.4 + width / 2, vals, width, label=label)
    ax.set_xticks(np.arange(len(cats)), cats, rotation=20)
    ax.set_ylabel("exact task-code match [%]")
    ax.set_ylim(0, 105)
    ax.axhline(97, color="grey", lw=0.8, ls="--")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("multibot bench nlu")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def garbage(backend: str, n: int = 2000, seed: int = 0) -> dict:
    """Lines of random bytes (decoded as UTF-8 with replacement, and as Latin-1) and random
    printable ASCII through the planner: how many plans have tasks (each one is motion nobody
    asked for)."""
    from multibot.core.planner import make_planner

    rng = np.random.default_rng(seed)
    planner = make_planner(*parse_spec(backend)[:1], **parse_spec(backend)[1])
    moved: list[str] = []
    try:
        for i in range(n):
            size = int(rng.integers(1, 48))
            if i % 3 == 2:
                text = "".join(chr(int(c)) for c in rng.integers(32, 127, size))
            else:
                data = bytes(int(b) for b in rng.integers(0, 256, size))
                text = data.decode("utf-8", errors="replace") if i % 3 == 0 else \
                    data.decode("latin-1")
            text = text.replace("\n", " ").replace("\r", " ")
            planner.reset()
            if planner.plan(text).tasks:
                moved.append(text)
    finally:
        planner.close()
    return {"n": n, "moved": len(moved), "examples": moved[:10]}
