start: {x: 1, y: 1, theta: 0, x: 2}
destination: {x: 2, y: 2}
planner: {speed_set: 4294967297, max_iterations: 010, progress_window: 1e3}
map: {source: random, seed: -1, obstacles: 4294967299}
robot: {}
