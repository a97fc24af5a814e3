"""PX4's MAVLink conventions that both sides need: custom flight modes, landed states, the
offboard setpoint masks (PX4 ``px4_custom_mode.h``, MAVLink ``common.xml``). No I/O here."""

from __future__ import annotations

import os

os.environ.setdefault("MAVLINK20", "1")  # MAVLink 2 framing, as PX4 and MAVSDK use

from pymavlink.dialects.v20 import common as mavlink  # noqa: E402

from multibot.robots.interface import FlightMode  # noqa: E402

# main modes (custom_mode bits 16-23) and AUTO sub-modes (bits 24-31)
MAIN_POSCTL, MAIN_AUTO, MAIN_OFFBOARD = 3, 4, 6
AUTO_READY, AUTO_TAKEOFF, AUTO_LOITER, AUTO_MISSION, AUTO_RTL, AUTO_LAND = 1, 2, 3, 4, 5, 6

MODE_NAMES = {(MAIN_POSCTL, 0): "POSCTL", (MAIN_OFFBOARD, 0): "OFFBOARD",
              (MAIN_AUTO, AUTO_READY): "AUTO.READY", (MAIN_AUTO, AUTO_TAKEOFF): "AUTO.TAKEOFF",
              (MAIN_AUTO, AUTO_LOITER): "AUTO.LOITER", (MAIN_AUTO, AUTO_MISSION): "AUTO.MISSION",
              (MAIN_AUTO, AUTO_RTL): "AUTO.RTL", (MAIN_AUTO, AUTO_LAND): "AUTO.LAND"}


def custom_mode(main: int, sub: int = 0) -> int:
    return (main << 16) | (sub << 24)


def split_mode(custom: int) -> tuple[int, int]:
    return (custom >> 16) & 0xFF, (custom >> 24) & 0xFF


def mode_name(custom: int) -> str:
    return MODE_NAMES.get(split_mode(custom), f"custom {custom:#x}")


LANDED_STATE = {FlightMode.LANDED: mavlink.MAV_LANDED_STATE_ON_GROUND,
                FlightMode.TAKING_OFF: mavlink.MAV_LANDED_STATE_TAKEOFF,
                FlightMode.FLYING: mavlink.MAV_LANDED_STATE_IN_AIR,
                FlightMode.LANDING: mavlink.MAV_LANDED_STATE_LANDING}
FLIGHT_MODE = {v: k for k, v in LANDED_STATE.items()}

# SET_POSITION_TARGET_LOCAL_NED type_mask bits: 1 = ignore that field
IGNORE_POS = 0b111
IGNORE_VEL = 0b111 << 3
IGNORE_ACC = 0b111 << 6
IGNORE_YAW = 1 << 10
IGNORE_YAW_RATE = 1 << 11
POSITION_MASK = IGNORE_VEL | IGNORE_ACC | IGNORE_YAW_RATE  # position + yaw
VELOCITY_MASK = IGNORE_POS | IGNORE_ACC | IGNORE_YAW  # velocity + yaw rate

RESULT_NAMES = {mavlink.MAV_RESULT_ACCEPTED: "accepted",
                mavlink.MAV_RESULT_TEMPORARILY_REJECTED: "temporarily rejected",
                mavlink.MAV_RESULT_DENIED: "denied", mavlink.MAV_RESULT_UNSUPPORTED: "unsupported",
                mavlink.MAV_RESULT_FAILED: "failed"}

__all__ = ["mavlink"]
