"""The command line refuses every bad argument in one line with exit code 2, never a traceback:
the cases of issue 13 as real processes, and a fuzz test over every numeric option."""

import json
import os
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from multibot.cli import build_parser, main

BAD = [
    ["run", "UAV take off", "--seed", "-1"],
    ["run", "UAV take off", "--seed", "99999999999999999999999"],
    ["sim", "--seed", "4294967296"],
    ["serve", "--speed", "nan"],
    ["console", "--speed", "-2", "--no-web"],
    ["serve", "--port", "99999"],
    ["serve", "--port", "0"],
    ["run", ""],
    ["run", "   "],
    ["run"],
    ["sim", "--scale", "inf"],
    ["sim", "--run", "1e300"],
    ["bench", "sim", "--seconds", "0"],
    ["bench", "missions", "--seeds", "-3"],
    ["bench", "perception", "--frames", "0"],
    ["serve", "--token", ""],
    ["serve", "--token", "short"],
    ["serve", "--host", ""],
    ["prompt", "--library", "/nonexistent/library.yaml"],
    ["bench", "perception", "--model", "/nonexistent.onnx", "--frames", "1"],
    ["sim", "--camera", "/tmp/multibot-never-written.png", "--pose", "0,0,nan"],
    ["sim", "--world", "/nonexistent/world.yaml"],
    ["sim", "--arena", "nan"],
    ["sim", "--arena", "1e9"],
    ["sim", "--boxes", "1,99999999999999999999"],
    ["run", "UAV take off", "--arena", "1" + "0" * 400],
]


@pytest.mark.parametrize("argv", BAD, ids=" ".join)
def test_a_bad_argument_is_one_line_and_exit_code_2(argv):
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", *argv], capture_output=True,
                          text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "error" in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr and "Mission: None" not in proc.stdout


def test_a_command_with_a_bidi_override_is_escaped_on_the_terminal():
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", "run", "--plan-json",
                           '{"tasks": []}', "--seed", "1"], capture_output=True, text=True,
                          timeout=120)
    assert "\u202e" not in proc.stdout
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", "plan",
                           "UAV take off \u202e\x1b[31m"], capture_output=True, text=True,
                          timeout=120)
    assert "\u202e" not in proc.stdout and "\x1b" not in proc.stdout
    assert "\\u202e" in proc.stdout and "\\x1b" in proc.stdout


_WEIRD = st.one_of(
    st.sampled_from(["-1", "0", "1", "nan", "inf", "-inf", "1e309", "99999999999999999999999",
                     "4294967295", "4294967296", "65535", "65536", "0.5", "", " ", "1_000",
                     "0x10", "\u0663", "\ud800", "--", "-", "1e-400"]),
    st.integers(-(10**25), 10**25).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.text(max_size=12),
)
_OPTIONS = {
    "run": ["--seed", "--realtime"],
    "sim": ["--seed", "--scale", "--run", "--realtime"],
    "serve": ["--seed", "--speed", "--port", "--host"],
    "console": ["--seed", "--speed", "--port", "--host"],
    "bench missions": ["--seeds", "--first-seed"],
    "bench sim": ["--seed", "--seconds"],
    "bench perception": ["--frames", "--seed"],
    "bench nlu": ["--limit"],
    "train nlu": ["--seed", "--per-label", "--dev-seed"],
    "train perception": ["--frames-per-world", "--epochs", "--seed", "--threads"],
}
_RANGES = {"seed": (0, 2**32 - 1), "port": (1, 65535), "speed": (0, 1000), "seeds": (1, 10**5),
           "first_seed": (0, 2**32 - 1), "realtime": (0, 1000), "scale": (1, 400),
           "run": (0, 3600), "seconds": (0, 3600), "frames": (1, 10**6), "limit": (1, 10**6),
           "per_label": (1, 10**6), "dev_seed": (0, 2**32 - 1), "epochs": (1, 1000),
           "threads": (1, 64), "frames_per_world": (1, 10**5)}


@st.composite
def _argv(draw):
    command = draw(st.sampled_from(sorted(_OPTIONS)))
    options = draw(st.lists(st.sampled_from(_OPTIONS[command]), min_size=1, max_size=3,
                            unique=True))
    argv = command.split()
    for option in options:
        argv += [option, draw(_WEIRD)]
    return argv


@settings(max_examples=300, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(argv=_argv())
def test_fuzzed_arguments_parse_within_range_or_fail_in_one_line(argv, capsys):
    capsys.readouterr()
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:
        err = capsys.readouterr().err
        assert exc.code == 2 and len(err.strip().splitlines()) == 1, err
        assert "Traceback" not in err
        return
    for name, (lo, hi) in _RANGES.items():
        value = getattr(args, name, None)
        if value is not None and not isinstance(value, bool) and name in " ".join(argv):
            assert lo <= value <= hi, (name, value)


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(options=st.lists(st.sampled_from(["--seed", "--scale"]), min_size=1, max_size=2,
                        unique=True),
       values=st.lists(_WEIRD, min_size=2, max_size=2))
def test_multibot_sim_runs_or_refuses_whatever_the_numbers(options, values, capsys):
    argv = ["sim"]
    for option, value in zip(options, values, strict=False):
        argv += [option, value]
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    assert code in (0, 2), (argv, code, out.err)
    if code == 2:
        assert len(out.err.strip().splitlines()) == 1


def test_multibot_run_writes_its_audit_log(tmp_path):
    env = {**os.environ, "MULTIBOT_AUDIT_DIR": str(tmp_path)}
    plan = '{"tasks": [{"robot": "uav", "task": "takeoff", "params": {"altitude": 2}}]}'
    proc = subprocess.run([sys.executable, "-m", "multibot.cli", "run", "--plan-json", plan,
                           "--seed", "1", "--json"], capture_output=True, text=True, timeout=120,
                          env=env)
    assert proc.returncode == 0, proc.stderr
    (path,) = tmp_path.glob("audit-*.jsonl")
    records = [json.loads(line) for line in path.read_text().splitlines()]
    kinds = [r["kind"] for r in records]
    assert kinds[:3] == ["session", "command", "plan"] and kinds[-1] == "outcome"
    assert "task" in kinds and records[-1]["success"] is True
