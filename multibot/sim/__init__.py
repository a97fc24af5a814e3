"""The built-in simulator: arena, quadrotor, differential-drive UGV, LiDAR and cameras.

It stands in for the paper's ROS + Gazebo + PX4 (§3.1, Figure 8) behind the robot seam
(multibot/robots/interface.py): commands in, sensor messages out.

Modules
    world      WorldSpec (arena, boxes, stickers, starts), the world file's models, ``to_dict``
    worldgen   ``generate_world``: seeded, always-solvable worlds (flood fill reachability)
    floor      the floor: a periodic concrete-and-grid tile and one patch per sticker, mipmapped
    camera     rendering through the camera model of multibot/robots/camera.py:
               ``render_downward(world, pose, info)``, front camera
    render     top-down drawing for ``multibot sim --render``
    quadrotor  rigid body + PX4-style cascaded controller
    ugv        diff drive, acceleration limits, collisions, drifting odometry
    lidar      vectorised 2D ray casting
    simulator  Simulator: fixed step, sensor ticks, clock, snapshots, events
    drivers    SimClock, SimUav, SimUgv: the seam's implementation; ``sim_team(sim)``
    backend    SimRobots: the ``sim`` robot backend (multibot/app/robots.py)

Conventions and defaults (all in ``SimConfig`` and the parameter dataclasses)
    physics/controller step 1/240 s; position/velocity loops at 60 Hz, attitude/rate at 240 Hz
    UAV: 1.5 kg, max tilt 35 deg, 4 m/s horizontal, climb 2 m/s, descent 1 m/s; must be armed
         before takeoff or setpoints; disarms itself on touchdown after ``land``
    UGV: footprint radius 0.35 m, 1.5 m/s, 2 rad/s, 1 m/s^2, 3 rad/s^2; a step into a box or
         wall is undone, the UGV stops, ``collisions`` counts, a ``collision`` event is logged
    LiDAR: 360 beams from -pi, 10 m, 10 Hz, sigma 1 cm, scan plane 0.3 m (lower boxes unseen);
         beams that hit nothing read ``inf``
    downward camera: 640 x 480, 90 deg horizontal FOV (fx = fy = 320 px, cx = 319.5,
         cy = 239.5), 30 Hz, at the body origin looking down; image up = body forward, image
         right = body right; ``CameraImage.pose`` is the UAV's estimated pose at the frame
    front camera (UGV): 320 x 240, 90 deg, 10 Hz, 0.2 m ahead and 0.3 m up, looking forward
    UAV estimate: truth + Gauss-Markov error (2 cm, tau 2 s), 60 Hz; UGV odometry: per-run
         scale errors (1 % linear, 3 % turn) + a random walk per metre rolled
    determinism: one seed -> byte-identical worlds, trajectories and sensor data

Cost (``multibot bench sim``, CPU time, this 2-core machine shared by other jobs): a physics
step 10-20 us, a LiDAR scan 0.1-0.15 ms, a downward frame 0.6 ms (one pose) to 0.8 ms (a
flight) plus 0.2 ms of noise, a front frame 0.5-0.6 ms (``bench sim`` prints each render
stage). Frames are rendered only when asked for (or at their tick with ``eager_sensors``), and
reused while nothing in view moves; the robot layer reads the downward camera only while
searching.
"""
