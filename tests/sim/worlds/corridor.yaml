# A small test arena: one box straight ahead of the UGV, sticker 6 in the open.
arena: {size: 12.0}
obstacles:
  - {x: 2.0, y: 0.0, w: 1.0, h: 2.0, yaw: 0.0, height: 1.0}
  - {x: -2.0, y: 3.0, w: 2.0, h: 0.6, yaw: 0.5, height: 0.8}
landmarks:
  - {number: 6, x: 0.0, y: -3.0, yaw: 0.7}
  - {number: 9, x: 3.0, y: 3.0, yaw: -2.0}
robots:
  ugv: {x: -1.0, y: 0.0, yaw: 0.0}
  uav: {x: -1.0, y: -1.5, yaw: 0.0}
