"""The audit log: JSON lines per session, escaped, never in the way of the robots."""

import json
import threading

from multibot.audit import ENV, AuditLog, audit_dir


def test_records_are_json_lines_with_controls_escaped(tmp_path):
    log = AuditLog(tmp_path)
    log.record("command", text="UAV take off \u202e\x1b[31m", source="web")
    log.record("plan", tasks=[{"robot": "uav", "task": "takeoff", "params": {}}])
    log.close()
    raw = log.path.read_bytes()
    assert b"\xe2\x80\xae" not in raw and b"\x1b" not in raw  # neither U+202E nor ESC as such
    assert b"\\u202e" in raw and b"\\u001b" in raw
    lines = [json.loads(line) for line in raw.decode().splitlines()]
    assert [r["kind"] for r in lines] == ["command", "plan"]
    assert [r["seq"] for r in lines] == [1, 2] and lines[0]["session"] == log.session
    assert lines[0]["text"] == "UAV take off \u202e\x1b[31m"  # nothing lost


def test_one_file_per_session_appended_from_many_threads(tmp_path):
    a, b = AuditLog(tmp_path), AuditLog(tmp_path)
    threads = [threading.Thread(target=lambda i=i: [a.record("manual", i=i, k=k)
                                                     for k in range(50)]) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    b.record("command", text="x")
    assert a.path != b.path
    assert len(a.records()) == 200 and len(b.records()) == 1


def test_the_directory_comes_from_the_environment_then_the_config(monkeypatch, tmp_path):
    monkeypatch.setenv(ENV, str(tmp_path / "env"))
    assert audit_dir("/from/config") == tmp_path / "env"
    monkeypatch.delenv(ENV)
    assert audit_dir(str(tmp_path / "cfg")) == tmp_path / "cfg"
    monkeypatch.setenv("XDG_STATE_HOME", str(tmp_path / "state"))
    assert audit_dir() == tmp_path / "state" / "multibot"


def test_an_unwritable_directory_turns_the_log_off_without_an_error(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    log = AuditLog(blocker / "audit")
    log.record("command", text="x")
    log.record("command", text="y")
    assert "audit log is off" in capsys.readouterr().err
