"""The simulator's vehicle flown by clients the project did not write: MAVSDK (PX4's own SDK,
the native 4.x library) for a whole flight, pymavlink for PX4's offboard rules."""

from __future__ import annotations

import math
import time

import pytest

from tests.ros.conftest import SimServer, wait_for

mavsdk = pytest.importorskip("mavsdk")
pytestmark = pytest.mark.netns


@pytest.fixture(scope="module")
def vehicle_sim():
    server = SimServer(serve="mavlink", rtf=4.0)
    yield server
    server.stop()


def test_mavsdk_arms_takes_off_flies_offboard_to_a_point_lands_and_disarms(vehicle_sim):
    from mavsdk import ComponentType, Configuration, Mavsdk
    from mavsdk.plugins.action import Action
    from mavsdk.plugins.offboard import Offboard, PositionNedYaw
    from mavsdk.plugins.telemetry import Telemetry

    sdk = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
    assert sdk.add_any_connection("udpin://127.0.0.1:14540").name == "SUCCESS"
    system = sdk.first_autopilot(10.0)
    assert system is not None, "no autopilot found on 14540"
    telemetry, action, offboard = Telemetry(system), Action(system), Offboard(system)
    assert wait_for(lambda: telemetry.health().is_global_position_ok
                    and telemetry.health().is_home_position_ok, 10.0)
    action.arm()
    assert wait_for(telemetry.armed, 2.0)
    action.takeoff()
    assert wait_for(lambda: telemetry.position().relative_altitude_m > 2.2, 10.0)
    assert telemetry.in_air()
    # PX4's order: a setpoint first, then start offboard, then keep streaming
    offboard.set_position_ned(PositionNedYaw(0.0, 0.0, -3.0, 0.0))
    offboard.start()
    offboard.set_position_ned(PositionNedYaw(4.0, -3.0, -3.0, 90.0))

    def at_target():
        p = telemetry.position_velocity_ned().position
        return math.dist((p.north_m, p.east_m, p.down_m), (4.0, -3.0, -3.0)) < 0.3

    assert wait_for(at_target, 15.0)
    assert abs(telemetry.attitude_euler().yaw_deg - 90.0) < 5.0
    offboard.stop()
    action.land()
    assert wait_for(lambda: not telemetry.in_air(), 20.0)
    assert wait_for(lambda: not telemetry.armed(), 5.0), "PX4 disarms on touchdown"
    p = telemetry.position_velocity_ned().position
    assert math.dist((p.north_m, p.east_m), (4.0, -3.0)) < 0.5


def _client():
    from pymavlink import mavutil

    conn = mavutil.mavlink_connection("udpin:127.0.0.1:14550", source_system=250)
    assert conn.wait_heartbeat(timeout=5) is not None
    return conn


def _mode(conn, timeout=2.0):
    from multibot.ros import px4

    msg = conn.recv_match(type="HEARTBEAT", blocking=True, timeout=timeout)
    return px4.mode_name(msg.custom_mode)


def _ack(conn, command, timeout=2.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        msg = conn.recv_match(type="COMMAND_ACK", blocking=True, timeout=0.2)
        if msg is not None and msg.command == command:
            return msg.result
    return None


def test_offboard_needs_a_setpoint_stream_and_its_loss_holds_then_lands(vehicle_sim):
    from multibot.ros import px4
    from multibot.ros.px4 import mavlink

    conn = _client()
    m = conn.mav
    set_mode = mavlink.MAV_CMD_DO_SET_MODE
    m.command_long_send(1, 1, set_mode, 0, 1, px4.MAIN_OFFBOARD, 0, 0, 0, 0, 0)
    assert _ack(conn, set_mode) == mavlink.MAV_RESULT_TEMPORARILY_REJECTED
    m.command_long_send(1, 1, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
    assert _ack(conn, mavlink.MAV_CMD_COMPONENT_ARM_DISARM) == mavlink.MAV_RESULT_ACCEPTED

    def setpoint():
        m.set_position_target_local_ned_send(0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED,
                                             px4.POSITION_MASK | px4.IGNORE_YAW,
                                             0, 0, -2.0, 0, 0, 0, 0, 0, 0, 0, 0)

    setpoint()
    m.command_long_send(1, 1, set_mode, 0, 1, px4.MAIN_OFFBOARD, 0, 0, 0, 0, 0)
    assert _ack(conn, set_mode) == mavlink.MAV_RESULT_ACCEPTED
    end = time.monotonic() + 1.5
    while time.monotonic() < end:  # stream at 10 Hz wall (40 Hz of sim time)
        setpoint()
        time.sleep(0.1)
    assert _mode(conn) == "OFFBOARD"
    pos = conn.recv_match(type="LOCAL_POSITION_NED", blocking=True, timeout=2)
    assert pos.z < -1.0, "it climbed towards the setpoint"
    # the stream stops: hold at once (0.5 s of sim time), then land after 5 s
    assert wait_for(lambda: _mode(conn, 0.5) == "AUTO.LOITER", 2.0)
    assert wait_for(lambda: _mode(conn, 0.5) == "AUTO.LAND", 4.0)
    assert wait_for(lambda: _landed_state(conn) == mavlink.MAV_LANDED_STATE_ON_GROUND, 8.0)
    conn.close()


def _landed_state(conn):
    msg = conn.recv_match(type="EXTENDED_SYS_STATE", blocking=True, timeout=0.5)
    return None if msg is None else msg.landed_state
