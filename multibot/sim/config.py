"""Configuration, events and counter-based noise of the simulator (``simulator.py``)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from multibot.robots.camera import default_camera_info, front_camera_info
from multibot.robots.interface import CameraInfo
from multibot.sim.lidar import LidarParams
from multibot.sim.quadrotor import QuadParams
from multibot.sim.ugv import UgvParams

UGV_BODY = (0.7, 0.5, 0.35)  # [m] length, width, height of the UGV as drawn by the cameras
UGV_COLOUR = (40, 160, 40)  # BGR
STREAM = {"uav_est": 1, "ugv": 2, "lidar": 3, "camera": 4, "front": 5, "imu": 6}


@dataclass
class SimConfig:
    """Rates [Hz], noise and vehicle parameters of one simulation."""

    dt: float = 1.0 / 240.0  # [s] physics and controller step
    estimator_rate: float = 60.0  # [Hz] UAV pose/velocity estimate
    camera_rate: float = 30.0  # [Hz] UAV downward camera
    front_camera_rate: float = 10.0  # [Hz] UGV front camera
    camera_info: CameraInfo = field(default_factory=default_camera_info)
    front_info: CameraInfo = field(default_factory=front_camera_info)
    camera_noise: float = 2.0  # [grey levels] 1 sigma per colour channel (grey frame: its luma)
    camera_blur: float = 0.0  # [px] Gaussian blur sigma (0: none)
    pose_noise: float = 0.02  # [m] UAV estimate error (Gauss-Markov, 1 sigma)
    yaw_noise: float = 0.01  # [rad]
    pose_noise_tau: float = 2.0  # [s] correlation time of the estimate error
    velocity_noise: float = 0.02  # [m/s]
    imu_gyro_noise: float = 0.005  # [rad/s]
    imu_accel_noise: float = 0.05  # [m/s^2]
    wind: tuple[float, float] = (0.0, 0.0)  # [m/s] mean wind (east, north)
    gust: float = 0.0  # [m/s] gust std (first-order Gauss-Markov, ``gust_tau``)
    gust_tau: float = 3.0  # [s]
    uav_endurance: float = 1200.0  # [s] hover time on a full battery
    ugv_endurance: float = 7200.0  # [s] driving time on a full battery
    eager_sensors: bool = False  # compute every scan and frame at its tick
    lidar: LidarParams = field(default_factory=LidarParams)
    quad: QuadParams = field(default_factory=QuadParams)
    ugv: UgvParams = field(default_factory=UgvParams)

    def divisor(self, rate: float) -> int:
        return max(1, int(round(1.0 / (rate * self.dt))))


@dataclass(frozen=True)
class SimEvent:
    """Something that happened in the world: ``kind`` is collision, armed, disarmed, takeoff,
    landed or battery_empty."""

    time: float  # [s]
    robot: str
    kind: str
    x: float = 0.0  # [m]
    y: float = 0.0  # [m]


class TickRng:
    """Counter-based noise: the generator for (stream, tick) is Philox keyed by (seed, stream)
    with the tick in its counter (Salmon et al., "Parallel random numbers: as easy as 1, 2, 3",
    SC 2011), so a sensor's noise depends on its tick only, not on when it was asked for; a
    counter reset costs ~9 us where a fresh ``default_rng`` costs ~50 us."""

    def __init__(self, seed: int, stream: int) -> None:
        self._key = np.array([seed, stream], np.uint64)
        self._bits = np.random.Philox(key=self._key)
        self.generator = np.random.Generator(self._bits)

    def at(self, tick: int) -> np.random.Generator:
        self._bits.state = {"bit_generator": "Philox",
                            "state": {"counter": np.array([0, 0, tick, 0], np.uint64),
                                      "key": self._key},
                            "buffer": np.zeros(4, np.uint64), "buffer_pos": 4,
                            "has_uint32": 0, "uinteger": 0}
        return self.generator


