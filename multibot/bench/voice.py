"""``multibot bench voice``: spoken commands from typed ones, recognised offline, then planned.

The typed commands (``multibot/data/voice/commands.txt``, written by hand and frozen before the
first measurement; or ``--dev N`` commands of the NLU generator, for tuning) are spoken by
espeak-ng in several voices and speeds, padded with a quarter second of silence, and mixed with
pink noise made by sox at a given signal-to-noise ratio (``--snr``, default 10 dB, measured as
the power ratio over the whole recording). The audio is generated at bench time into the cache
folder, never committed.

For each recording and language model: the word error rate against the spoken form of the typed
command, the plan accuracy (the transcript's plan equals the typed command's plan: same tasks,
or both refused; for an override word, the same override), the confidence, and the latency per
utterance (recognition, and recognition + planning) on this machine.
"""

from __future__ import annotations

import hashlib
import re
import shutil
import subprocess
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from multibot.voice.audio import SAMPLE_RATE, Audio, load_wav
from multibot.voice.language import spoken_words

VOICES = (("en-us", 160), ("en-us+f3", 180), ("en-gb", 145), ("en-gb-x-rp+m3", 200))
NEW_VOICES = (("en-us-nyc", 170), ("en-gb-scotland", 150))  # only in the second set
SETS = {  # --set: the typed commands and the voices that say them
    "old": ("commands.txt", VOICES),  # the first frozen set (issue 14, sessions 1-2)
    "new": ("commands2.txt", VOICES + NEW_VOICES),  # the second (session 3), other phrasings
}
OLD_CONFIRM_BELOW = 0.3  # the interfaces' rule before the calibrated confidence (for comparison)
DEV_SEED = 101  # generated dev commands (not the language model's corpus seed)
PAD = 0.25  # [s] silence before and after the words
DEFAULT_SNR = 10.0  # [dB]


@dataclass(frozen=True)
class Utterance:
    command: str
    voice: str
    speed: int  # [words per minute]
    snr: float | None  # [dB]; None: clean

    @property
    def condition(self) -> str:
        return "clean" if self.snr is None else f"{self.snr:g} dB SNR"


def commands_path(name: str = "commands.txt") -> Path:
    return Path(str(resources.files("multibot") / "data" / "voice" / name))


def dev_commands(n: int, seed: int = DEV_SEED) -> list[str]:
    """``n`` commands of the NLU generator for tuning (never a frozen test set), as an operator
    would say them (wrapped: "please", "drone, ..."): the six tasks, land / return / hold,
    sequences of 2-3 steps and refusals; typo-free (every spoken word in the dictionary) and
    plain ASCII, and in their spoken form (``x = -3`` -> ``x minus three``: espeak-ng would
    read "equals"), so that what is said is what was typed."""
    from multibot.domain.competency import default_library
    from multibot.nlu.compose import EXTRA, SIX, Composer
    from multibot.voice.language import EXTRA_PRONUNCIATIONS, cmu_dictionary

    known = cmu_dictionary().keys() | EXTRA_PRONUNCIATIONS.keys()
    comp = Composer(default_library(), seed)
    out: list[str] = []
    i = 0
    while len(out) < n and i < 50 * n:
        r = i % 12
        if r < 6:
            command = comp.single(SIX[i % 6])["command"]
        elif r < 8:
            command = comp.single(EXTRA[i % 3])["command"]
        elif r < 11:
            command = comp.sequence(2 if r < 10 else 3)["command"]
        else:
            command = comp.refusal()["command"]
        i += 1
        words = spoken_words(command)
        if command.isascii() and words and all(w in known for w in words):
            out.append(" ".join(words))
    return out


def load_commands(path: str | Path | None = None) -> list[str]:
    """The typed commands of the benchmark: one a line, ``#`` comments skipped."""
    lines = Path(path or commands_path()).read_text(encoding="utf-8").splitlines()
    return [ln.strip() for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]


def tools_missing() -> list[str]:
    return [tool for tool in ("espeak-ng", "sox") if shutil.which(tool) is None]


def as_said(text: str) -> str:
    """What espeak-ng is given: acronyms spelled as letters (``UAV`` -> ``U.A.V.``), as an
    operator says them (espeak-ng reads ``UAV`` as one word, "you-av")."""
    return re.sub(r"\b(uav|ugv)(s?)\b", lambda m: ".".join(m.group(1).upper()) + "." + m.group(2),
                  text, flags=re.IGNORECASE)


def speak(text: str, voice: str, speed: int, out: Path) -> None:
    """espeak-ng says ``text`` into ``out`` (WAV), padded with silence by sox."""
    raw = out.with_suffix(".raw.wav")
    subprocess.run(["espeak-ng", "-v", voice, "-s", str(speed), "-w", str(raw), as_said(text)],
                   check=True, capture_output=True, timeout=30)
    subprocess.run(["sox", str(raw), "-r", str(SAMPLE_RATE), "-c", "1", "-b", "16", str(out),
                    "pad", str(PAD), str(PAD)], check=True, capture_output=True, timeout=30)
    raw.unlink()


def pink_noise(seconds: float, seed: int) -> np.ndarray:
    """Pink noise from sox (float samples), seeded."""
    proc = subprocess.run(["sox", "-R", "-n", "-r", str(SAMPLE_RATE), "-c", "1", "-b", "16",
                           "-e", "signed-integer", "-t", "raw", "-", "synth", f"{seconds:.3f}",
                           "pinknoise"], check=True, capture_output=True, timeout=30,
                          env={"PATH": "/usr/bin:/bin", "SOX_OPTS": ""})
    noise = np.frombuffer(proc.stdout, dtype="<i2").astype(np.float64)
    rng = np.random.default_rng(seed)  # sox -R repeats itself: shift it per recording
    return np.roll(noise, int(rng.integers(len(noise) or 1)))


def add_noise(audio: Audio, snr_db: float, seed: int) -> Audio:
    """``audio`` plus pink noise at ``snr_db`` (power over the whole recording)."""
    speech = audio.samples.astype(np.float64)
    noise = pink_noise(audio.seconds + 0.01, seed)[:len(speech)]
    p_speech, p_noise = np.mean(speech ** 2), np.mean(noise ** 2) or 1.0
    gain = np.sqrt(p_speech / (p_noise * 10 ** (snr_db / 10)))
    mixed = speech + gain * noise
    peak = np.max(np.abs(mixed)) or 1.0
    if peak > 32767:
        mixed *= 32767 / peak
    return Audio(np.round(mixed).astype(np.int16))


def recording(utt: Utterance, folder: Path) -> Audio:
    """The recording of ``utt``, generated into ``folder`` on first use."""
    said = f"{as_said(utt.command)}|{utt.voice}|{utt.speed}"
    key = hashlib.sha256(said.encode()).hexdigest()[:16]
    path = folder / f"{key}.wav"
    if not path.is_file():
        folder.mkdir(parents=True, exist_ok=True)
        speak(utt.command, utt.voice, utt.speed, path)
    audio = load_wav(path)
    if utt.snr is not None:
        audio = add_noise(audio, utt.snr, int(key, 16) % (1 << 31))
    return audio


def word_errors(reference: list[str], hypothesis: list[str]) -> int:
    """Substitutions + deletions + insertions (Levenshtein distance over words)."""
    row = list(range(len(hypothesis) + 1))
    for i, r in enumerate(reference, 1):
        prev, row[0] = row[0], i
        for j, h in enumerate(hypothesis, 1):
            prev, row[j] = row[j], min(row[j] + 1, row[j - 1] + 1, prev + (r != h))
    return row[-1]


def utterances(commands: list[str], snrs: tuple[float | None, ...],
               voices: tuple[tuple[str, int], ...] = VOICES) -> list[Utterance]:
    return [Utterance(c, v, s, snr) for snr in snrs for c in commands for v, s in voices]


def _outcome(text: str, planner: Any) -> dict[str, Any]:
    """What a command leads to: an override, or the plan's tasks (empty: refused)."""
    from multibot.voice.overrides import spoken_override

    action = spoken_override(text)
    if action is not None:
        return {"override": action}
    planner.reset()
    return {"tasks": planner.plan(text).to_dict()["tasks"]}


def _same(a: dict[str, Any], b: dict[str, Any]) -> bool:
    from multibot.bench.nlu import tasks_match

    if "override" in a or "override" in b:
        return a.get("override") == b.get("override")
    return tasks_match(a["tasks"], b["tasks"])


def run_benchmark(commands: list[str], *, models: tuple[str, ...] = ("library", "generic"),
                  snrs: tuple[float | None, ...] = (None, DEFAULT_SNR),
                  generic_every: int = 4, folder: Path | None = None,
                  voices: tuple[tuple[str, int], ...] = VOICES,
                  progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Figures per language model and noise condition (see the module docstring)."""
    from multibot.core.planner import make_planner
    from multibot.voice.language import cache_dir
    from multibot.voice.recognizer import Recognizer

    folder = folder or cache_dir() / "voice" / "bench"
    planner = make_planner("tuned")
    planner.memory_turns = 0
    expected = {c: _outcome(c, planner) for c in commands}
    rows: dict[str, list[dict[str, Any]]] = {}
    try:
        for model in models:
            t0 = time.perf_counter()
            rec = Recognizer(model)  # type: ignore[arg-type]
            load_s = time.perf_counter() - t0
            todo = utterances(commands, snrs, voices)
            if model == "generic":  # ten times slower: a spread subset
                todo = todo[::generic_every]
            for i, utt in enumerate(todo):
                audio = recording(utt, folder)
                c0 = time.process_time()
                heard = rec.transcribe(audio)
                cpu_s = time.process_time() - c0
                t1 = time.perf_counter()
                got = _outcome(heard.text, planner)
                plan_s = time.perf_counter() - t1
                runs = bool(got.get("tasks"))
                ref = spoken_words(utt.command)
                rows.setdefault(model, []).append({
                    "command": utt.command, "voice": utt.voice, "speed": utt.speed,
                    "condition": utt.condition, "transcript": heard.text,
                    "confidence": heard.confidence, "lowest_posterior": heard.lowest_posterior,
                    "words_heard": [list(w) for w in heard.words],
                    "errors": word_errors(ref, heard.text.split()),
                    "words": len(ref), "correct": _same(expected[utt.command], got),
                    "decode_s": heard.seconds, "total_s": heard.seconds + plan_s,
                    "decode_cpu_s": cpu_s, "runs": runs,
                    "audio_s": audio.seconds, "load_s": load_s})
                if progress and (i + 1) % 40 == 0:
                    progress(f"  {model}: {i + 1}/{len(todo)}")
    finally:
        planner.close()
    return {"commands": len(commands), "voices": [f"{v} {s} wpm" for v, s in voices],
            "summary": summarise(rows), "per_voice": per_voice(rows), "rows": rows}


def confirmations(rows: list[dict[str, Any]],
                  unasked: Callable[[dict[str, Any]], bool]) -> dict[str, float]:
    """How often the operator would be asked to confirm a right plan, and how often a wrong
    plan (one that would move robots: not refused, not an override) would run unasked, when
    the interfaces run a row's plan without asking where ``unasked(row)``."""
    right = [r for r in rows if r["correct"]]
    wrong = [r for r in rows if not r["correct"] and r.get("runs", True)]
    return {"right_asked": sum(not unasked(r) for r in right) / max(1, len(right)),
            "wrong_unasked": sum(unasked(r) for r in wrong) / max(1, len(wrong)),
            "right": len(right), "wrong_that_would_run": len(wrong)}


def fit_confidence(rows: list[dict[str, Any]]) -> tuple[float, ...]:
    """The confidence model's weights fitted on bench rows (generated dev commands only)."""
    from multibot.voice.confidence import features, fit

    heard = [r for r in rows if r["words_heard"] and (r["correct"] or r["runs"])]
    return fit([features([tuple(w) for w in r["words_heard"]]) for r in heard],
               [r["correct"] for r in heard])


def summarise(rows: dict[str, list[dict[str, Any]]]) -> list[dict[str, Any]]:
    out = []
    for model, items in rows.items():
        for cond in sorted({r["condition"] for r in items}, key=lambda c: c != "clean"):
            sel = [r for r in items if r["condition"] == cond]
            right = [r["confidence"] for r in sel if r["correct"]]
            wrong = [r["confidence"] for r in sel if not r["correct"]]
            out.append({
                "model": model, "condition": cond, "utterances": len(sel),
                "wer": sum(r["errors"] for r in sel) / max(1, sum(r["words"] for r in sel)),
                "plan_accuracy": len(right) / max(1, len(sel)),
                "decode_median_s": float(np.median([r["decode_s"] for r in sel])),
                "decode_max_s": float(np.max([r["decode_s"] for r in sel])),
                "cpu_median_s": float(np.median([r.get("decode_cpu_s", 0.0) for r in sel])),
                "cpu_p95_s": float(np.percentile([r.get("decode_cpu_s", 0.0) for r in sel], 95)),
                "total_p95_s": float(np.percentile([r["total_s"] for r in sel], 95)),
                "confidence_right": float(np.median(right)) if right else None,
                "confidence_wrong": float(np.median(wrong)) if wrong else None,
                "load_s": sel[0]["load_s"]})
    return out


def per_voice(rows: dict[str, list[dict[str, Any]]]) -> list[dict[str, Any]]:
    """Plan accuracy and word error rate per language model, voice and noise condition."""
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for model, items in rows.items():
        for r in items:
            groups.setdefault((model, f"{r['voice']} {r['speed']} wpm", r["condition"]),
                              []).append(r)
    return [{"model": m, "voice": v, "condition": c, "utterances": len(sel),
             "plan_accuracy": sum(r["correct"] for r in sel) / len(sel),
             "wer": sum(r["errors"] for r in sel) / max(1, sum(r["words"] for r in sel))}
            for (m, v, c), sel in groups.items()]


def format_report(report: dict[str, Any]) -> str:
    lines = [f"{report['commands']} typed commands x {len(report['voices'])} voices "
             f"({', '.join(report['voices'])})", "",
             "| language model | condition | utterances | WER | plan accuracy | decode median / "
             "max s | decode CPU median / p95 s | recognise+plan p95 s | confidence right / "
             "wrong | load s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for s in report["summary"]:
        conf = " / ".join("-" if c is None else f"{c:.2f}"
                          for c in (s["confidence_right"], s["confidence_wrong"]))
        lines.append(f"| {s['model']} | {s['condition']} | {s['utterances']} | "
                     f"{s['wer'] * 100:.1f} % | {s['plan_accuracy'] * 100:.1f} % | "
                     f"{s['decode_median_s']:.2f} / {s['decode_max_s']:.2f} | "
                     f"{s.get('cpu_median_s', 0.0):.2f} / {s.get('cpu_p95_s', 0.0):.2f} | "
                     f"{s['total_p95_s']:.2f} | {conf} | {s['load_s']:.2f} |")
    lines += ["", "| language model | voice | condition | utterances | WER | plan accuracy |",
              "|---|---|---|---|---|---|"]
    lines += [f"| {v['model']} | {v['voice']} | {v['condition']} | {v['utterances']} | "
              f"{v['wer'] * 100:.1f} % | {v['plan_accuracy'] * 100:.1f} % |"
              for v in report.get("per_voice", [])]
    return "\n".join(lines)
