"""The console: scripted lines, the prompt_toolkit loop (pipe input), and the command line."""

import io
import math
import os
import socket
import subprocess
import sys
import time

from prompt_toolkit.input import create_pipe_input
from prompt_toolkit.output import DummyOutput

from multibot.ui.console import Console, status_line
from tests.ui.conftest import reply


def _run(session, lines, **kw):
    out = io.StringIO()
    Console(session, out=out, colour=False, **kw).run_lines(lines)
    return out.getvalue()


def test_plan_shown_then_table_1_messages_then_the_result(make_session):
    session = make_session([reply(("uav", "takeoff", {"altitude": 2.0}))], realtime_factor=8.0)
    text = _run(session, ["UAV take off to 2 m"], web_url="http://127.0.0.1:9/")
    lines = text.splitlines()
    assert "Dashboard: http://127.0.0.1:9/" in text
    plan = next(i for i, t in enumerate(lines) if "Plan: 1. uav.takeoff(altitude=2.0)" in t)
    go = next(i for i, t in enumerate(lines) if "Obtained the task, executing." in t)
    done = next(i for i, t in enumerate(lines) if "Mission complete" in t)
    assert plan < go < done
    assert "you: UAV take off to 2 m" in text


def test_console_words_never_reach_the_model(make_session):
    session = make_session()
    text = _run(session, ["help", "status", "landmarks", "mode", "mode participant",
                          "UAV take off", "stop", "log 3"])
    assert "Console commands:" in text
    assert "UAV landed (" in text and "UGV idle (" in text
    assert "landmarks found: none" in text
    assert "mode: multibotgpt" in text
    assert "Participant Control" in text and "Refused" in text
    assert "STOP (console): robots braking." in text
    assert session.backend.calls == []


def test_a_command_behind_a_running_one_is_queued_and_the_console_says_so(make_session, gate):
    def slow(messages):
        gate.wait(10)
        return reply(("uav", "takeoff", {}))

    session = make_session(respond=slow)
    out = io.StringIO()
    console = Console(session, out=out, colour=False)
    console.handle("UAV take off")
    deadline = time.monotonic() + 10
    while not session.state()["planning"] and time.monotonic() < deadline:
        time.sleep(0.02)
    console.handle("UAV take off again")
    console.handle("stop")
    gate.set()
    session.wait_idle(10)
    console.flush()
    text = out.getvalue()
    assert "Queued (position 1)" in text and "1 queued command(s) dropped" in text


def test_trial_commands(make_session):
    session = make_session()
    text = _run(session, ["trial start P9", "trial done", "trial score 12 1", "trial score 8 2"])
    assert "trial #1 started (MultiBotGPT Control)" in text
    assert "finished in" in text and "must be from 0 to 10" in text
    assert "saved to" in text
    assert session.trials.records()[0]["self_evaluation"] == 8


def test_the_prompt_loop_handles_ctrl_c_as_stop_and_keeps_going(make_session, tmp_path):
    session = make_session()
    out = io.StringIO()
    console = Console(session, out=out, colour=False)
    with create_pipe_input() as pipe:
        pipe.send_text("status\r")
        pipe.send_text("\x03")  # Ctrl-C at the prompt
        pipe.send_text("landmarks\r")
        pipe.send_text("quit\r")
        code = console.run_interactive(input=pipe, output=DummyOutput(),
                                       history_path=tmp_path / "history")
    text = out.getvalue()
    assert code == 0
    assert "t=" in text and "mode=multibotgpt" in text
    assert "STOP (console (Ctrl-C)): robots braking." in text
    assert "landmarks found: none" in text
    assert (tmp_path / "history").read_text().count("+status") == 1


def test_status_line_shows_task_progress_and_queue():
    state = {"t": 12.5, "mode": "mix", "busy": True, "queue": ["x"], "robots": {
        "uav": {"x": 1.0, "y": 2.0, "z": 3.0, "state": "flying"},
        "ugv": {"x": -1.0, "y": 0.5, "z": 0.0, "state": "manual"}},
        "current": {"index": 1, "total": 2, "task": "uav.searchNum(number=5)",
                    "searching": True, "progress": 0.25}}
    line = status_line(state)
    assert "UAV flying (1.0, 2.0, 3.0)" in line and "UGV manual (-1.0, 0.5)" in line
    assert "1/2 uav.searchNum(number=5) 25%" in line and "1 queued" in line


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_multibot_console_from_a_pipe_prints_where_the_dashboard_is(tmp_path):
    port = _free_port()
    env = {**os.environ, "OMP_WAIT_POLICY": "PASSIVE"}
    proc = subprocess.run(
        [sys.executable, "-m", "multibot.cli", "console", "--backend", "similarity",
         "--port", str(port), "--results", str(tmp_path / "t.jsonl")],
        input="help\nstatus\n", capture_output=True, text=True, timeout=120, env=env)
    assert proc.returncode == 0, proc.stderr
    assert f"Dashboard: http://127.0.0.1:{port}/" in proc.stdout
    assert "Console commands:" in proc.stdout and "mode=multibotgpt" in proc.stdout


def test_console_and_dashboard_share_one_session(tmp_path):
    """`multibot console` serves the dashboard too: a command sent from the web shows up, and
    runs, in the console."""
    import queue
    import threading

    import httpx

    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "multibot.cli", "console", "--backend", "similarity", "--speed",
         "8", "--port", str(port), "--results", str(tmp_path / "t.jsonl")],
        stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        env={**os.environ, "OMP_WAIT_POLICY": "PASSIVE"})
    lines: queue.Queue[str] = queue.Queue()
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()

    def wait_for(text, timeout=90.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                line = lines.get(timeout=0.5)
            except queue.Empty:
                continue
            if text in line:
                return line
        raise AssertionError(f"the console never printed {text!r}")

    try:
        url = wait_for("Dashboard: ").split("Dashboard: ", 1)[1].strip()
        answer = httpx.post(url + "api/command", json={"text": "drone take off"}, timeout=10,
                            headers={"Origin": url.rstrip("/")})  # as the page sends it
        assert answer.status_code == 202
        wait_for("you: drone take off")
        wait_for("Plan: 1. uav.takeoff()")
        wait_for("Mission complete")
        proc.stdin.write("quit\n")
        proc.stdin.flush()
        assert proc.wait(timeout=30) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_table_1_session_on_the_real_pipeline(tmp_path):
    """The paper's Table 1 exchange: the operator types "UAV looking for where number 5 is.",
    the console answers "Obtained the task, executing." and "Searching for target with
    coordinates (x, y)" and the found coordinates lie on the real sticker."""
    from multibot.ui.session import Session

    session = Session(seed=2, realtime_factor=10.0, backend="similarity",
                      results_path=tmp_path / "t.jsonl").start()
    try:
        out = io.StringIO()
        Console(session, out=out, colour=False).run_lines(["UAV looking for where number 5 is."])
        text = out.getvalue()
    finally:
        session.close()
    assert "Plan: 1. uav.searchNum(number=5)" in text
    assert "MultiBotGPT: Obtained the task, executing." in text
    line = next(t for t in text.splitlines() if "Searching for target with coordinates (" in t)
    x, y = (float(v) for v in line.split("coordinates (")[1].split(")")[0].split(","))
    mark = session.world.landmark(5)
    assert math.hypot(x - mark.x, y - mark.y) < 0.5
    assert "Mission complete" in text and "found number 5 at" in text


def test_a_bad_world_file_is_refused_with_its_reason(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", "console", "--no-web",
                           "--world", str(tmp_path / "missing.yaml")],
                          input="", capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0 and "cannot read world file" in proc.stderr


def test_multibot_serve_with_a_token(tmp_path):
    import signal

    import httpx

    port = _free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "multibot.cli", "serve", "--backend", "similarity", "--port",
         str(port), "--token", "tok-123-456-789-abc", "--results", str(tmp_path / "t.jsonl")],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        first = proc.stdout.readline()
        assert first.strip() == f"MultiBotGPT dashboard: http://127.0.0.1:{port}/?token=tok-123-456-789-abc"
        base = f"http://127.0.0.1:{port}"
        deadline = time.monotonic() + 30
        while True:
            try:
                bare = httpx.get(base + "/api/health", timeout=2)
                break
            except httpx.TransportError:
                assert time.monotonic() < deadline, "the dashboard never answered"
                time.sleep(0.2)
        assert bare.status_code == 403
        ok = httpx.get(base + "/api/state", headers={"X-Multibot-Token": "tok-123-456-789-abc"},
                       timeout=5)
        assert ok.status_code == 200 and ok.json()["mode"] == "multibotgpt"
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=20) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_a_bidi_override_or_an_escape_in_a_command_is_shown_escaped(make_session):
    session = make_session([reply(("uav", "takeoff", {"altitude": 2.0}))], realtime_factor=8.0)
    text = _run(session, ["UAV take off \u202effo ekat\x1b[2J now"])
    assert "\u202e" not in text and "\x1b" not in text
    assert "\\u202effo ekat\\x1b[2J" in text


def test_serve_off_loopback_without_a_token_makes_one_up_and_needs_it(tmp_path):
    """``--host 127.0.0.2`` is not 127.0.0.1: a token is made up, printed, and required."""
    import signal

    import httpx

    port = _free_port()
    env = {k: v for k, v in os.environ.items() if k != "MULTIBOT_TOKEN"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "multibot.cli", "serve", "--backend", "similarity", "--host",
         "127.0.0.2", "--port", str(port), "--results", str(tmp_path / "t.jsonl")],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    try:
        first = proc.stdout.readline().strip()
        prefix = f"MultiBotGPT dashboard: http://127.0.0.2:{port}/?token="
        assert first.startswith(prefix), first
        token = first[len(prefix):]
        assert len(token) >= 16
        base = f"http://127.0.0.2:{port}"
        deadline = time.monotonic() + 30
        while True:
            try:
                bare = httpx.post(base + "/api/stop", headers={"Origin": base}, timeout=2)
                break
            except httpx.TransportError:
                assert time.monotonic() < deadline, "the dashboard never answered"
                time.sleep(0.2)
        assert bare.status_code == 403
        assert httpx.post(base + "/api/stop", headers={"X-Multibot-Token": ""},
                          timeout=5).status_code == 403
        ok = httpx.post(base + "/api/stop", headers={"X-Multibot-Token": token}, timeout=5)
        assert ok.status_code == 200
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=20) == 0
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
