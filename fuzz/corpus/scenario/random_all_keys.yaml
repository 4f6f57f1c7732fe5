map:
  source: random
  width: 50
  height: 40
  resolution: 0.1
  obstacles: 4
  seed: 18446744073709551615
  min_size: 1
  max_size: 3
  circle_share: 0.25
  rotate_rectangles: true
  keep_clear: 2
start: {x: 5, y: 5, theta: 1.0}
destination: {x: 45, y: 35}
robot: norma
