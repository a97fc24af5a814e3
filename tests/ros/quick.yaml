# tests: give up quickly when no robot answers
robots:
  ros2:
    connect_timeout: 2.0
