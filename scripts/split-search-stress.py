"""Two UAVs split the arena for one digit (bench missions' fleet_one_digit_two_uavs_split)
in-process, paced at RTF x real time, with asynchronous detection (as over ROS 2) slowed by
DELAY s of wall time per frame: a loaded machine, where detection falls behind the frames.

    PYTHONPATH=. python scripts/split-search-stress.py RTF DELAY SEEDS   # e.g. 4 0.15 0-9
"""

import sys
import time

import numpy as np

from multibot.app.robots import open_robots
from multibot.bench.missions import FLEET_SCENARIOS, FLEET_STREAM
from multibot.core.dispatch import Dispatcher
from multibot.domain.competency import default_library
from multibot.domain.landmarks import LandmarkLibrary
from multibot.robots.layer import LayerConfig
from multibot.robots.perception.detector import DigitDetector
from multibot.sim.worldgen import generate_world


class SlowDetector:
    def __init__(self, delay: float) -> None:
        self.detector, self.delay = DigitDetector(), delay

    def detect(self, image, info=None, pose=None):
        time.sleep(self.delay)
        return self.detector.detect(image, info, pose)


def main() -> None:
    rtf, delay = float(sys.argv[1]), float(sys.argv[2])
    first, last = (int(v) for v in sys.argv[3].split("-"))
    scenario = next(s for s in FLEET_SCENARIOS if s.name == "fleet_one_digit_two_uavs_split")
    ok = 0
    for seed in range(first, last + 1):
        world = generate_world(seed, fleet={"uav": 2, "ugv": 2})
        plan, _, _ = scenario.build(world, np.random.default_rng([seed, FLEET_STREAM]))
        backend = open_robots("sim", world, seed=seed, realtime_factor=rtf)
        library = default_library().for_site(world.site).for_fleet(backend.team.robots)
        with Dispatcher(backend.team, library, LandmarkLibrary(), site=world.site,
                        detector=SlowDetector(delay),
                        config=LayerConfig(sync_detection=False)) as dispatcher:
            t0 = backend.team.clock.now()
            results = dispatcher.execute(plan)
            took = backend.team.clock.now() - t0
        backend.close()
        success = all(r.success for r in results)
        ok += success
        why = next((r.reason for r in results if not r.success), "")
        print(f"seed {seed:3d} {'ok  ' if success else 'FAIL'} {took:6.1f} s {why}", flush=True)
    print(f"{ok} of {last - first + 1} succeeded")


if __name__ == "__main__":
    main()
