"""APF heading and the follower's swept-arc safety check."""

import math

import numpy as np

from multibot.robots.control.follower import PathFollower, arc_gap
from multibot.robots.interface import Pose
from multibot.robots.planning.apf import apf_heading


def test_apf_bends_the_heading_away_from_a_close_obstacle():
    free, _ = apf_heading((2.0, 0.0), np.zeros((0, 2)), 0.35)
    assert free == 0.0
    left_wall = np.array([[0.3, 0.6], [0.5, 0.6], [0.7, 0.6]])
    heading, push = apf_heading((2.0, 0.0), left_wall, 0.35)
    assert heading < 0.0 and push > 0.0  # turned right, away from the points on the left
    far = np.array([[0.3, 3.0]])
    assert apf_heading((2.0, 0.0), far, 0.35)[1] == 0.0  # beyond the influence distance


def test_arc_gap_straight_and_turning():
    wall = np.array([[1.5, y] for y in np.linspace(-1, 1, 41)])
    gap = arc_gap(wall, 0.0, 0.35)
    assert 1.5 - 0.35 - 0.06 <= gap <= 1.5 - 0.35
    beside = np.array([[0.6, 0.55]])  # beside a straight run, in the way of a left turn
    assert arc_gap(beside, 0.0, 0.35) == math.inf
    assert arc_gap(beside, 1.0, 0.35) < 1.0


def test_follower_stops_before_an_obstacle_and_reaches_a_free_goal():
    f = PathFollower([(0.0, 0.0), (3.0, 0.0)])
    wall = np.array([[0.5, y] for y in np.linspace(-0.5, 0.5, 21)])
    cmd = f.step(Pose(0.0, 0.0), wall)
    assert cmd.linear == 0.0  # it stops (and the field turns it away)
    cmd = f.step(Pose(0.0, 0.0), np.zeros((0, 2)))
    assert 0.0 < cmd.linear <= f.config.speed_max and not cmd.blocked
    assert f.step(Pose(2.95, 0.02), np.zeros((0, 2))).done


def test_a_robot_at_rest_against_a_box_turns_on_the_spot_toward_its_path():
    """Touching a box beside it, with the path behind: a disc turning in place sweeps
    nothing, so the follower turns (it used to stand still for good)."""
    follower = PathFollower([(0.0, 0.0), (-3.0, 0.0)])
    box_face = np.array([[0.36 + 0.02 * i, y] for i in range(3)
                         for y in np.linspace(-0.5, 0.5, 21)])
    cmd = follower.step(Pose(0.0, 0.0, 0.0, yaw=0.0), box_face, speed=0.0)
    assert cmd.linear == 0.0 and abs(cmd.angular) > 1.0


def test_moving_with_no_clear_turn_keeps_the_roomiest_one():
    """Rolling at full speed with a box ahead-right and a wall on the left, none of the turns is
    clear for the braking distance: the command keeps the turn with the most room (it used to
    fall back to straight on, into the box)."""
    follower = PathFollower([(0.0, 0.0), (2.0, 1.2)])
    pts = np.array([[0.8, y] for y in np.linspace(-0.6, -0.15, 10)] +
                   [[x, 1.3] for x in np.linspace(0.0, 2.0, 41)])
    cmd = follower.step(Pose(0.0, 0.0, 0.0, yaw=0.0), pts, speed=1.5)
    assert cmd.angular > 1.0
    assert arc_gap(pts, cmd.angular / 1.5, 0.35) > arc_gap(pts, 0.0, 0.35) + 0.3
