"""The session: queue policy, stop, control modes, manual control, trials."""

import math
import time

import pytest

from multibot.domain.errors import RefusalError
from tests.ui.conftest import reply


def _wait(predicate, timeout=10.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.05)
    return False


def test_commands_behind_a_running_one_are_queued_then_refused(make_session, gate):
    def slow_model(messages):
        gate.wait(10)
        return reply(("uav", "takeoff", {}))

    s = make_session(respond=slow_model, queue_limit=2)
    assert s.submit("UAV take off").status == "accepted"
    assert _wait(lambda: s.state()["planning"])
    second = s.submit("UAV take off again")
    assert (second.status, second.position) == ("queued", 1)
    assert s.submit("and again").position == 2
    refused = s.submit("one too many")
    assert refused.status == "refused" and "already waiting" in refused.reason
    assert s.state()["queue"] == ["UAV take off again", "and again"]
    texts = [e.text for e in s.events.since(0)]
    assert any(t.startswith("Queued (position 1)") for t in texts)
    assert texts[-2:] == ["one too many",
                          "Refused: 2 commands are already waiting: STOP, or wait for the "
                          "running plan to finish."]


def test_stop_drops_the_queue_and_the_plan_being_worked_out(make_session, gate):
    s = make_session(respond=lambda m: (gate.wait(10), reply(("uav", "takeoff", {})))[1])
    s.submit("UAV take off")
    s.submit("UAV take off again")
    assert _wait(lambda: s.state()["planning"])
    s.stop(source="test")  # returns at once, though the model has not answered
    stop = s.events.find("stop")[0]
    assert "1 queued command(s) dropped" in stop.text
    gate.set()
    assert s.wait_idle(10)
    assert any("stopped while planning" in e.text for e in s.events.find("stop"))
    assert s.events.find("plan") == []  # the late plan never ran
    assert s.runtime.backend.sim.snapshot()["robots"]["uav"]["z"] < 0.05


def test_typed_stop_never_reaches_the_model(make_session):
    s = make_session()
    for word in ("stop", "STOP", " halt "):
        assert s.submit(word).status == "stopped"
    assert s.backend.calls == []
    assert len(s.events.find("stop")) == 3


def test_refusal_from_the_model_is_reported_and_nothing_moves(make_session):
    s = make_session(replies=['{"tasks": [], "error": "the UGV cannot fly"}'])
    s.submit("UGV fly to 3 m")
    assert s.wait_idle(10)
    refused = s.events.find("refused")
    assert refused and "the UGV cannot fly" in refused[0].text
    assert s.state()["robots"]["ugv"]["state"] == "idle"


def test_participant_mode_refuses_commands_and_hands_over_both_robots(make_session):
    s = make_session()
    s.set_mode("participant")
    result = s.submit("UAV take off")
    assert result.status == "refused" and "Participant Control" in result.reason
    assert s.state()["manual"]["allowed"] == ["uav", "ugv"]
    with pytest.raises(RefusalError, match="unknown mode"):
        s.set_mode("autopilot")


def test_mix_mode_drives_only_the_ugv_by_hand(make_session):
    s = make_session()
    with pytest.raises(RefusalError, match="not under manual control"):
        s.manual.command("ugv", vx=0.5)
    s.set_mode("mix")
    with pytest.raises(RefusalError, match="MultiBotGPT flies the UAV"):
        s.manual.command("uav", vx=1.0)
    cmd = s.manual.command("ugv", vx=50.0, wz=-50.0)  # clamped to the library's limits
    limits = s.library.robots["ugv"].limits
    assert cmd.vx == limits.speed_max and cmd.wz < 0


def test_mix_mode_refuses_a_plan_that_would_drive_the_ugv(make_session):
    s = make_session(replies=[reply(("ugv", "goToUavLoc", {}))])
    s.set_mode("mix")
    s.submit("UGV go under the UAV")
    assert s.wait_idle(10)
    assert "Mix Control" in s.events.find("refused")[0].text


def test_manual_driving_moves_the_ugv_and_the_dead_man_stops_it(make_session):
    s = make_session()
    s.set_mode("participant")
    start = s.state()["robots"]["ugv"]
    s.manual.command("ugv", vx=0.6)
    assert _wait(lambda: math.dist((start["x"], start["y"]), (s.state()["robots"]["ugv"]["x"],
                                                               s.state()["robots"]["ugv"]["y"]))
                 > 0.2)
    # no further commands: the dead-man timer brakes it
    sim = s.runtime.backend.sim
    assert _wait(lambda: abs(sim.snapshot()["robots"]["ugv"]["v"]) < 1e-3, timeout=5)


def test_manual_takeoff_then_stop_holds_the_uav(make_session):
    s = make_session()
    s.set_mode("participant")
    s.manual.takeoff(2.0)
    assert _wait(lambda: s.state()["robots"]["uav"]["z"] > 1.0, timeout=15)
    s.manual.command("uav", vx=2.0)
    s.stop(source="test")
    assert _wait(lambda: math.hypot(*(s.runtime.backend.sim.snapshot()["robots"]["uav"][k]
                                      for k in ("vx", "vy"))) < 0.2, timeout=10)


def test_a_trial_finishes_when_the_ugv_reaches_its_digit(make_session):
    s = make_session()
    trial = s.trial_start("participant", "P07")
    assert trial["running"] and trial["target"] in range(1, 10)
    mark = s.world.landmark(trial["target"])
    assert not s.check_trial({"ugv": {"x": mark.x + 1.5, "y": mark.y}})  # not there yet
    assert s.trial_state()["running"]
    assert s.check_trial({"ugv": {"x": mark.x + 0.5, "y": mark.y - 0.5}})
    done = s.trial_state()
    assert done["success"] and done["awaiting_answers"] and done["completion_s"] >= 0
    record = s.trial_answer(6, 4)
    assert (record["self_evaluation"], record["consumption"]) == (6, 4)
    assert s.trials.records()[0]["participant"] == "P07"
    assert s.trial_state() is None


def test_stop_says_braking_then_halted_from_the_ugv_odometry(make_session):
    """STOP while the UGV drives at full speed: it brakes (and the dashboard says so) for as
    long as its own odometry says it moves, then the log says where it halted."""
    s = make_session(realtime_factor=2.0)
    s.set_mode("participant")
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline:
        s.manual.command("ugv", vx=1.5)
        time.sleep(0.1)
    assert abs(s.runtime.team.ugv.odometry().twist.vx) > 1.2
    s.stop(source="test")
    seen = []
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline and (not seen or seen[-1] != "halted"):
        state = s.state()["robots"]["ugv"]["state"]
        if not seen or seen[-1] != state:
            seen.append(state)
        time.sleep(0.02)
    assert seen[0] == "braking" and seen[-1] == "halted", seen
    stop_line = s.events.find("stop")[-1]
    assert "braking" in stop_line.text and "halted" not in stop_line.text
    assert _wait(lambda: s.events.find("halted"), timeout=3)
    halted, = s.events.find("halted")  # the UAV was on the ground: only the UGV stopped
    assert halted.data["robot"] == "ugv" and halted.text.startswith("UGV halted at (")
    assert halted.seq > stop_line.seq
    assert 0.5 < halted.data["distance"] < 1.5 and halted.data["seconds"] > 1.0


def test_the_audit_log_answers_why_did_the_drone_move(make_session, tmp_path):
    from multibot.audit import AuditLog

    audit = AuditLog(tmp_path / "audit")
    s = make_session(replies=[reply(("uav", "takeoff", {"altitude": 2.0}))], audit=audit)
    s.submit("UAV take off \u202e please")
    assert s.wait_idle(60)
    s.set_mode("participant")
    s.manual.command("uav", vx=1.0)
    s.manual.command("uav", vx=1.0)  # the same again: one line, not two
    s.stop(source="web")
    records = audit.records()
    kinds = [r["kind"] for r in records]
    for kind in ("session", "command", "reply", "plan", "task", "result", "done", "manual",
                 "stop"):
        assert kind in kinds, (kind, kinds)
    assert kinds.index("command") < kinds.index("reply") < kinds.index("plan") \
        < kinds.index("task") < kinds.index("result")
    command = records[kinds.index("command")]
    assert command["source"] == "operator" and "\\u202e" in command["text"]  # escaped text
    reply_line = records[kinds.index("reply")]
    assert "takeoff" in reply_line["reply"] and reply_line["command"].startswith("UAV take off")
    plan = records[kinds.index("plan")]
    assert plan["plan"]["tasks"][0] == {"robot": "uav", "task": "takeoff",
                                        "params": {"altitude": 2.0}}
    uav = [r for r in records if r.get("robot") == "uav"]
    assert {r["kind"] for r in uav} >= {"task", "result", "manual"}
    manual = [r for r in records if r["kind"] == "manual"]
    assert len(manual) == 1 and manual[0]["sent"]["vx"] == 1.0
    # the stop is recorded after the manual command, with its source; a "halted" line from
    # the robots' odometry may follow it at any moment
    last_stop = max(i for i, k in enumerate(kinds) if k == "stop")
    assert last_stop > kinds.index("manual") and "web" in records[last_stop]["text"]
    assert "\u202e" not in audit.path.read_text("ascii")


def test_a_fleet_session_shows_every_robot_and_stops_one_by_name(make_session):
    from multibot.sim.worldgen import generate_world
    from multibot.ui.console import status_line

    s = make_session(world=generate_world(3, fleet={"uav": 2, "ugv": 2}))
    state = s.state()
    assert set(state["robots"]) == {"uav1", "uav2", "ugv1", "ugv2"}
    line = status_line(state)
    assert all(name in line for name in ("UAV1", "UAV2", "UGV1", "UGV2"))
    assert s.submit("stop uav2").status == "stopped"
    assert "STOP uav2" in s.events.find("stop")[-1].text
    assert s.runtime.dispatcher.layer.robot_preempted("uav2") is not None
    assert s.runtime.dispatcher.layer.robot_preempted("uav1") is None
    refused = s.submit("stop uav7")
    assert refused.status == "refused" and "no robot 'uav7'" in refused.reason
