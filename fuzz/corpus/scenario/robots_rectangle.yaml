name: rectangle robot
map: {source: geometry, width: 10, height: 8, resolution: 0.05}
start: {x: 1, y: 4, theta: 0.2, yaw_rate: -0.01}
destination: {x: 9, y: 4}
robot: {name: chair, length: 1.0, width: 0.6, axle_from_centre: 0.1, track_width: 0.5}
planner: {method: classic, speed_set: 15, sigma: 0.5, min_progress: 0.1, progress_window: 10, control_period: 0.1}
