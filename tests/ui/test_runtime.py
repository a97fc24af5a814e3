"""The dashboard's views come from the robot layer; the simulator's truth is only an overlay."""

import math

from multibot.app import robots as registry
from multibot.sim.backend import SimRobots
from multibot.ui.runtime import Runtime


class BlindSim(SimRobots):
    """The simulator as a real backend looks to the UI: nobody knows the true poses."""

    def truth(self):
        return None


def _runtime(library, robots="sim"):
    return Runtime(seed=2, realtime_factor=1.0, library=library, on_event=lambda e: None,
                   robots=robots)


def test_robots_are_the_layers_estimates_and_truth_is_separate(library):
    rt = _runtime(library)
    try:
        rt.team.clock.sleep(0.5)
        shown, truth = rt.robots(), rt.truth()
        assert set(shown) == set(truth) == {"uav", "ugv"}
        est = rt.dispatcher.poses()
        assert (shown["ugv"]["x"], shown["ugv"]["y"]) == (est["ugv"].x, est["ugv"].y)
        assert math.dist((shown["uav"]["x"], shown["uav"]["y"]),
                         (truth["uav"]["x"], truth["uav"]["y"])) < 0.2
        assert shown["uav"]["state"] == "landed" and shown["ugv"]["state"] == "idle"
    finally:
        rt.close()


def test_no_truth_overlay_with_a_backend_that_has_none(library, monkeypatch):
    monkeypatch.setitem(registry.ROBOT_BACKENDS, "blind", f"{__name__}:BlindSim")
    rt = _runtime(library, robots="blind")
    try:
        assert rt.truth() is None
        assert set(rt.robots()) == {"uav", "ugv"}
    finally:
        rt.close()
