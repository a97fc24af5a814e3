# The robotics competency library (paper §2.2.1, Figure 4: Missions, Parameters, Examples).
# Data, not code: adding a robot or a task is a change here plus its robot-side handler.
# Loaded and validated in one place: multibot/domain/competency.py.
version: 1

system:
  name: MultiBotGPT
  description: >-
    You are the language interface of MultiBotGPT, a control system for a team of robots in a
    square arena. The operator gives commands in plain language. You translate each command into
    an ordered list of task codes that the robots can execute, using only the robots, tasks and
    parameters listed below.
  concluding: >-
    Answer with the task codes only, in the order the operator wants them executed. Use only the
    robots, tasks and parameters above. Coordinates are metres in the arena frame, origin at the
    centre, x east, y north. If the command asks for something the robots cannot do (an unknown
    capability, a number outside 1-9, a point outside the arena, a ground robot asked to fly),
    answer with an empty task list and the reason.

arena:
  size: 20.0            # [m] side of the square arena, origin at its centre
  margin: 0.3           # [m] keep-out band inside the walls for goal points

robots:
  uav:
    kind: aerial
    description: a quadrotor UAV with a downward-looking camera that recognises digit landmarks
    aliases: [uav, drone, quadcopter, quadrotor, quad, copter, multicopter, multirotor, aircraft, flyer, uas, bird,
              aerial robot, aerial vehicle, flying robot, unmanned aerial vehicle,
              flying camera, flying machine, aerial platform, aerial agent]
    limits:
      altitude_min: 0.5     # [m]
      altitude_max: 10.0    # [m] ceiling
      speed_max: 4.0        # [m/s] horizontal
    tasks:
      takeoff:
        description: lift off and hold the given altitude (default 3 m)
        params:
          altitude: {type: float, unit: m, min: 0.5, max: 10.0, required: false, description: altitude to hold}
        examples:
          - command: UAV take off
            tasks: [{robot: uav, task: takeoff, params: {}}]
          - command: the drone takes off to 5 meters
            tasks: [{robot: uav, task: takeoff, params: {altitude: 5}}]
      goToPoint:
        description: fly to a point of the arena (taking off first if landed)
        params:
          x: {type: float, unit: m, bounds: arena, required: true, description: east coordinate}
          y: {type: float, unit: m, bounds: arena, required: true, description: north coordinate}
          z: {type: float, unit: m, min: 0.5, max: 10.0, required: false, description: altitude}
        examples:
          - command: UAV flies to the point (3, -4)
            tasks: [{robot: uav, task: goToPoint, params: {x: 3, y: -4}}]
          - command: drone go to x 2 y 5 at 6 m altitude
            tasks: [{robot: uav, task: goToPoint, params: {x: 2, y: 5, z: 6}}]
      searchNum:
        description: search the arena for a digit landmark and record its coordinates in the shared landmark library
        params:
          number: {type: int, min: 1, max: 9, required: true, description: the digit to find}
        examples:
          - command: Drones look for where the number 6 is
            tasks: [{robot: uav, task: searchNum, params: {number: 6}}]
          - command: UAV takes off looking for the number 2
            tasks: [{robot: uav, task: takeoff, params: {}}, {robot: uav, task: searchNum, params: {number: 2}}]
      land:
        description: land where the UAV is and disarm
        params: {}
        examples:
          - command: the drone lands
            tasks: [{robot: uav, task: land, params: {}}]
      returnToStart:
        description: "return to the start like PX4's RTL: climb to a safe altitude, fly to the take-off point, land"
        params: {}
        examples:
          - command: the UAV returns to the start
            tasks: [{robot: uav, task: returnToStart, params: {}}]
      hold:
        description: hover in place (or stay landed) for the given time
        params:
          seconds: {type: float, unit: s, min: 0.5, max: 600, required: true, description: how long to hold}
        examples:
          - command: drone, hover for 5 seconds
            tasks: [{robot: uav, task: hold, params: {seconds: 5}}]

  ugv:
    kind: ground
    description: a four-wheel differential-drive ground vehicle with a 2D LiDAR; it cannot fly
    aliases: [ugv, car, rover, vehicle, ground robot, ground vehicle, cart, truck, buggy, robot car,
              wheeled robot, mobile robot, ground unit, unmanned ground vehicle,
              ground platform, wheeled platform, ground agent]
    limits:
      speed_max: 1.5        # [m/s]
      yaw_rate_max: 2.0     # [rad/s]
    tasks:
      goPosition:
        description: drive to a point of the arena, planning around obstacles
        params:
          x: {type: float, unit: m, bounds: arena, required: true, description: east coordinate}
          y: {type: float, unit: m, bounds: arena, required: true, description: north coordinate}
        examples:
          - command: the car moves to (-2, 3)
            tasks: [{robot: ugv, task: goPosition, params: {x: -2, y: 3}}]
      goToUavLoc:
        description: drive to the point under the UAV
        params: {}
        examples:
          - command: UGV reaches below the UAV
            tasks: [{robot: ugv, task: goToUavLoc, params: {}}]
      goToNum:
        description: drive to a digit landmark whose coordinates the shared landmark library holds
        params:
          number: {type: int, min: 1, max: 9, required: true, description: the digit to reach}
        examples:
          - command: the car moves to the position of the number 6
            tasks: [{robot: ugv, task: goToNum, params: {number: 6}}]
          - command: The UAV finds the number 3 and then the car moves to the position of the number 6
            tasks: [{robot: uav, task: searchNum, params: {number: 3}}, {robot: ugv, task: goToNum, params: {number: 6}}]
      returnToStart:
        description: drive back to the UGV's start position, planning around obstacles
        params: {}
        examples:
          - command: the car goes back to where it started
            tasks: [{robot: ugv, task: returnToStart, params: {}}]
      hold:
        description: stop and wait where the UGV is for the given time
        params:
          seconds: {type: float, unit: s, min: 0.5, max: 600, required: true, description: how long to wait}
        examples:
          - command: the car waits for 10 seconds
            tasks: [{robot: ugv, task: hold, params: {seconds: 10}}]
