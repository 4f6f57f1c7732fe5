map:
  source: geometry
  width: 12
  height: 6
  unknown_is_free: true
  shapes:
    - circle: {x: 6, y: 3, radius: 0.5}
    - rectangle: {x: 3, y: 1, length: 1, width: 0.5, yaw: -0.7}
boundaries:
  - points: [[0, 0.5], [6, 0.6], [12, 0.5]]
    drivable: left
  - {points: [[0, 5.5], [12, 5.5]], drivable: right}
start: {x: 1, y: 3, theta: 0}
destination: {x: 11, y: 3}
robot:
  footprint: [[-0.4, -0.3], [0.5, -0.3], [0.6, 0], [0.5, 0.3], [-0.4, 0.3]]
  track_width: 0.54
  rotational_acceleration: 0.3
planner:
  speed_scale: 0.5
  length_scale: 0.2
  goal_weight: 3
  time_weight: 0.5
  arrival_tolerance: 0.4
  max_iterations: 2147483647
