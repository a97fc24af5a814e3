"""The operator's console (``multibot`` / ``multibot console``): the paper's terminal (§2.1).

A prompt with history and line editing (prompt_toolkit) over a ``Session``: the plan is shown
before it runs, then the live mission log as the paper's Table 1 prints it ("Obtained the task,
executing.", "Searching for target with coordinates (x, y)") and a status bar with each robot's
state and pose, the running task and a spinner while it searches. ``stop`` or Ctrl-C halts the
robots at once through the dispatcher, never through the language model.

Without a terminal (a pipe, a script) it reads one command per line, prints the same log, and on
end of input waits for the running plan before it exits.
"""

from __future__ import annotations

import sys
import threading
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any, TextIO

from multibot.domain.errors import RefusalError
from multibot.domain.fleet import robot_type
from multibot.domain.textsafe import escape_controls
from multibot.ui.events import Event

SPINNER = "⠋⠙⠹⠸⠼⠴⠦⠧⠇⠏"
COLOURS = {"info": "", "success": "\x1b[32m", "warning": "\x1b[33m", "error": "\x1b[31m"}
RESET = "\x1b[0m"
QUIT_WORDS = ("quit", "exit", "bye")

HELP = """\
Type a command in plain language, e.g.
  Drones look for where the number 6 is
  The UGV arrives under the UAV
Console commands:
  stop | Ctrl-C      halt every robot now (no language model involved)
  hold | land        hover in place / the UAV lands (also at once)
  stop uav2          one robot only (also hold ROBOT, land ROBOT); the others carry on
  voice [S]          speak a command: records S seconds (default 4) from the microphone
                     (or the WAV file in $MULTIBOT_VOICE_INPUT), shows what it heard, asks
                     before running it when unsure; a spoken stop / hold / land acts at once
  status             robots, running task, queue
  landmarks          landmarks found so far
  log [N]            the last N log lines (default 20)
  mode [NAME]        show or set the control mode: multibotgpt, mix, participant
  trial start|done|abort        time a trial (Table 2)
  trial score PERF CONS         the questionnaire: two scores 0-10
  help               this text
  quit | Ctrl-D      leave (robots are stopped first)"""


def format_event(event: Event, colour: bool = False) -> str:
    stamp = time.strftime("%H:%M:%S", time.localtime(event.time))
    who = "you" if event.kind == "command" else "MultiBotGPT"
    text = f"[{stamp}] {who}: {escape_controls(event.text)}"
    if colour and COLOURS.get(event.level):
        return COLOURS[event.level] + text + RESET
    return text


def status_line(state: dict[str, Any], tick: int = 0) -> str:
    """One line: each robot's state and pose, the running task, the queue."""
    parts = []
    for name, r in state["robots"].items():
        z = f", {r['z']:.1f}" if robot_type(name) == "uav" else ""
        parts.append(f"{name.upper()} {r.get('state') or '-'} ({r['x']:.1f}, {r['y']:.1f}{z})")
    current = state.get("current")
    if current:
        spin = SPINNER[tick % len(SPINNER)] if current.get("searching") else "▶"
        prog = current.get("progress")
        pct = f" {prog * 100:.0f}%" if isinstance(prog, int | float) else ""
        parts.append(f"{spin} {current['index']}/{current['total']} {current['task']}{pct}")
    elif state.get("busy"):
        parts.append(f"{SPINNER[tick % len(SPINNER)]} planning")
    if state.get("queue"):
        parts.append(f"{len(state['queue'])} queued")
    trial = state.get("trial")
    if trial and trial.get("running"):
        parts.append(f"trial #{trial['trial']} {trial['elapsed']:.1f} s")
    parts.append(f"t={state['t']:.1f}s mode={state['mode']}")
    return " | ".join(parts)


def _is_seconds(text: str) -> bool:
    try:
        return 0.5 <= float(text) <= 30.0
    except ValueError:
        return False


class Console:
    """Reads operator lines, runs them on the session, prints the mission log as it grows."""

    def __init__(self, session: Any, *, out: TextIO | None = None, web_url: str | None = None,
                 colour: bool | None = None, voice: Any = None) -> None:
        self.session = session
        self._voice_source = voice  # an AudioSource (multibot/voice/sources.py); None: default
        self._pending_voice: str | None = None  # a low-confidence transcript awaiting yes/no
        self._out = out  # None: whatever sys.stdout is when printing (patch_stdout swaps it)
        self.web_url = web_url
        self.colour = self.out.isatty() if colour is None else colour
        self._seen = session.events.last_seq
        self._printing = threading.Event()
        self._printer: threading.Thread | None = None
        self._tick = 0

    # ------------------------------------------------------------------ output
    @property
    def out(self) -> TextIO:
        return self._out or sys.stdout

    def say(self, text: str, *, formatted: bool = False) -> None:
        """Terminal lines; control and bidi characters escaped unless ``formatted`` (a
        ``format_event`` line: escaped already, its colours intended)."""
        if not formatted:  # line by line: a text of several lines (help) stays so
            text = "\n".join(escape_controls(line) for line in text.split("\n"))
        print(text, file=self.out, flush=True)

    def _follow(self) -> None:
        while self._printing.is_set():
            for event in self.session.events.wait(self._seen, timeout=0.2):
                self._seen = event.seq
                self.say(format_event(event, self.colour), formatted=True)

    def flush(self) -> None:
        """Print every log event not printed yet (from the calling thread)."""
        for event in self.session.events.since(self._seen):
            self._seen = event.seq
            self.say(format_event(event, self.colour), formatted=True)

    def banner(self) -> None:
        self.say("MultiBotGPT console. Type a command in plain language; 'help' lists the rest.")
        self.say(f"World: {self.session.world_label}; simulator at x"
                 f"{self.session.realtime_factor:g} "
                 f"real time, language backend: {self.session.backend_name}.")
        if self.web_url:
            self.say(f"Dashboard: {self.web_url}")

    # ------------------------------------------------------------------ lines
    def handle(self, line: str) -> bool:
        """Run one operator line; False means leave."""
        text = line.strip()
        if not text:
            return True
        word, _, rest = text.partition(" ")
        word = word.lower()
        if self._pending_voice is not None:
            self._confirm_voice(text)
            return True
        if word in QUIT_WORDS and not rest:
            return False
        elif word == "help" and not rest:
            self.say(HELP)
        elif word == "status" and not rest:
            self.say(status_line(self.session.state(), self._tick))
        elif word == "landmarks" and not rest:
            found = self.session.state()["landmarks"]
            self.say("landmarks found: " + (", ".join(
                f"{m['number']} at ({m['x']:.2f}, {m['y']:.2f})" for m in found) or "none"))
        elif word == "log" and (not rest or rest.isdigit()):
            for event in self.session.events.since(0)[-int(rest or 20):]:
                self.say(format_event(event, self.colour), formatted=True)
        elif word == "mode" and len(rest.split()) <= 1:
            self._mode(rest.lower())
        elif word == "trial" and rest:
            self._trial(rest.split())
        elif word == "voice" and (not rest or _is_seconds(rest)):
            self._voice(float(rest) if rest else None)
        else:  # the answer (accepted, queued, refused and why) comes through the log
            self.session.submit(text, source="console")
        return True

    def _voice(self, seconds: float | None) -> None:
        """Record, transcribe, then run, ask, or act on a spoken override at once."""
        from multibot.domain.errors import MultibotError
        from multibot.voice.listen import listen

        try:
            heard = listen(self._voice_source, seconds, say=self.say)
        except MultibotError as exc:
            self.say(f"voice: {exc}")
            return
        if heard.override is not None:
            self.session.stop(source="voice", action=heard.override)
        elif not heard.text:
            self.say("voice: nothing recognised; speak again (voice) or type the command")
        elif heard.confident:
            self.session.submit(heard.text, source="voice")
        else:
            self._pending_voice = heard.text
            self.say(f"Not sure I heard that right (confidence {heard.confidence:.2f}). "
                     "Run it? y / n (or type the command instead)")

    def _confirm_voice(self, answer: str) -> None:
        text, self._pending_voice = self._pending_voice, None
        reply = answer.strip().lower()
        if reply in ("y", "yes") and text:
            self.session.submit(text, source="voice")
        elif reply in ("n", "no", ""):
            self.say("Not run.")
        else:  # anything else is the operator's own command (an override acts as usual)
            self.say("Not run; taking what you typed instead.")
            self.handle(answer)

    def _mode(self, name: str) -> None:
        if not name:
            self.say(f"mode: {self.session.mode}")
            return
        try:
            self.session.set_mode(name)
        except RefusalError as exc:
            self.say(f"mode not changed: {exc.reason}")

    def _trial(self, args: list[str]) -> None:
        try:
            if args[0] == "start":
                trial = self.session.trial_start(self.session.mode, " ".join(args[1:]))
                target = f": find number {trial['target']}" if trial.get("target") else ""
                self.say(f"trial #{trial['trial']} started ({trial['condition_name']}){target}")
            elif args[0] in ("done", "abort"):
                trial = self.session.trial_finish(args[0] == "done", "" if args[0] == "done"
                                                  else "given up")
                self.say(f"trial #{trial['trial']} finished in {trial['elapsed']:.1f} s; "
                         "score it: trial score PERF CONS (0-10 each)")
            elif args[0] == "score" and len(args) == 3:
                trial = self.session.trial_answer(*(int(a) if a.isdigit() else a
                                                    for a in args[1:]))
                self.say(f"trial #{trial['trial']} saved to {self.session.trials.path}")
            else:
                self.say("usage: trial start [participant] | trial done | trial abort | "
                         "trial score PERF CONS")
        except RefusalError as exc:
            self.say(f"trial: {exc.reason}")

    # ------------------------------------------------------------------ loops
    def run_lines(self, lines: Iterable[str], *, wait: bool = True) -> int:
        """Non-interactive: one command per line; at the end wait until the robots are idle."""
        self.banner()
        self._start_printer()
        try:
            for line in lines:
                if not self.handle(line):
                    break
            if wait:
                self.session.wait_idle()
        except KeyboardInterrupt:
            self.session.stop(source="console")
        finally:
            self._stop_printer()
        return 0

    def run_interactive(self, *, input: Any = None, output: Any = None,
                        history_path: Path | None = None) -> int:
        """The prompt_toolkit loop: history, line editing, live log above, status below."""
        from prompt_toolkit import PromptSession
        from prompt_toolkit.history import FileHistory, InMemoryHistory
        from prompt_toolkit.patch_stdout import patch_stdout

        history: Any = InMemoryHistory()
        if history_path is not None:
            try:
                history_path.parent.mkdir(parents=True, exist_ok=True)
                history = FileHistory(str(history_path))
            except OSError:
                pass

        def toolbar() -> str:
            self._tick += 1
            return " " + status_line(self.session.state(), self._tick)

        prompt: PromptSession[str] = PromptSession(
            "multibot> ", history=history, bottom_toolbar=toolbar, refresh_interval=0.25,
            input=input, output=output)
        self.banner()
        with patch_stdout(raw=True):
            self._start_printer()
            try:
                while True:
                    try:
                        line = prompt.prompt()
                    except KeyboardInterrupt:  # Ctrl-C: halt the robots, keep the console
                        self.session.stop(source="console (Ctrl-C)")
                        continue
                    except EOFError:
                        break
                    if not self.handle(line):
                        break
            finally:
                self.session.stop(source="console exit", quiet=True)
                self._stop_printer()
        return 0

    def _start_printer(self) -> None:
        self._printing.set()
        self._printer = threading.Thread(target=self._follow, name="console-log", daemon=True)
        self._printer.start()

    def _stop_printer(self) -> None:
        time.sleep(0.05)
        self._printing.clear()
        if self._printer is not None:
            self._printer.join(timeout=2)
        self.flush()
