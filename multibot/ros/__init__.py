"""The robots over real protocols: ROS 2 (rclpy) for the UGV and the cameras, MAVLink (PX4
offboard, pymavlink) for the UAV. An adapter at the edge (STYLE.md §6): nothing outside this
package imports rclpy or pymavlink, and the robot-side modules here never import ``multibot.sim``.

Robot side (behind the seam of multibot/robots/interface.py):
    config.py        topics, namespaces, QoS, MAVLink URL, watchdog (pydantic; defaults = contract)
    conversions.py   ENU<->NED, FLU<->FRD, the seam's messages <-> ROS messages (one place)
    node.py          the process's rclpy context, node and executor thread; ``RosClock`` on /clock
    ugv.py           ``RosUgv``: cmd_vel out; odom, scan, camera in
    uav.py           ``MavlinkUav``: PX4 offboard over pymavlink; its camera over ROS 2
    backend.py       ``Ros2Backend``: the team, ``truth() -> None``, ``start``, ``close``
    record.py        ``--record FILE.mcap``: every topic and the mission events as a rosbag2 bag

Simulator side (``multibot sim --serve ros2,mavlink``; these import ``multibot.sim``):
    sim_ros.py       the UGV, the cameras and /clock as ROS 2 topics
    sim_px4.py       the UAV as a PX4-SITL-like MAVLink vehicle on UDP
    serve.py         runs the world and the two bridges until interrupted
"""

from __future__ import annotations

import os

LOCAL_DISCOVERY = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_LOCALHOST_ONLY": "1"}


def local_discovery_defaults() -> None:
    """Keep ROS 2 discovery on this host unless the user set otherwise (before rclpy.init)."""
    if "ROS_AUTOMATIC_DISCOVERY_RANGE" not in os.environ and "ROS_LOCALHOST_ONLY" not in os.environ:
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
