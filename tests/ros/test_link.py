"""The watchdog of one robot's messages: silence is judged as of the reader's last read."""

import time

from multibot.ros.node import STALLED_READER, Link


def test_silence_counts_from_the_last_message():
    link = Link("ugv", "/ugv/odom", 0.05)
    assert not link.present() and not link.seen
    link.touch()
    assert link.present()
    time.sleep(0.08)
    assert not link.present() and "no /ugv/odom" in link.why_absent()


def test_a_reader_that_could_not_run_is_not_a_lost_robot():
    reads = [time.monotonic()]
    link = Link("simulator", "/clock", 0.05, read_until=lambda: reads[0])
    link.touch()
    time.sleep(0.08)  # the reader has not run since the message: messages may be waiting
    assert link.present()
    reads[0] = time.monotonic()  # it ran, and nothing newer had come
    assert not link.present()
    assert link.newly_lost() is not None and link.newly_lost() is None  # reported once


def test_a_reader_stalled_for_long_no_longer_hides_a_silence():
    link = Link("simulator", "/clock", 0.05,
                read_until=lambda: time.monotonic() - STALLED_READER - 1.0)
    link.touch()
    time.sleep(0.08)
    assert not link.present()


def test_a_heartbeat_vouches_only_for_the_turn_before_its_last():
    from multibot.ros.node import Heartbeat

    beat = Heartbeat()
    start = beat.read_until()
    time.sleep(0.01)
    beat.beat()
    assert beat.read_until() == start  # one beat: the reader may not have read since
    beat.beat()
    assert beat.read_until() > start
