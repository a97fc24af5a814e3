"""The built-in robot backend ``sim``: the simulator behind the seam (``--robots sim``)."""

from __future__ import annotations

from multibot.robots.interface import Pose, RobotBackend
from multibot.sim.config import SimConfig
from multibot.sim.drivers import sim_team
from multibot.sim.simulator import Simulator
from multibot.sim.world import WorldSpec


class SimRobots(RobotBackend):
    """A :class:`Simulator` of ``world`` and the team over it; ``truth`` is its ground truth."""

    def __init__(self, world: WorldSpec, *, seed: int = 0, realtime_factor: float | None = None,
                 config: SimConfig | None = None) -> None:
        self.sim = Simulator(world, seed=seed, config=config, realtime_factor=realtime_factor)
        self.team = sim_team(self.sim)

    def truth(self) -> dict[str, Pose]:
        return self.sim.truth()

    def start(self, realtime_factor: float | None = None) -> None:
        self.sim.start(realtime_factor)

    def close(self) -> None:
        self.sim.close()
