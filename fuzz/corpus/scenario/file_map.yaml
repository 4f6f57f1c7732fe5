name: from a file
map: {source: file, file: ../ros/maps/corridor.yaml, unknown_is_free: false}
start: {x: 1.0, y: 2.0, theta: 0}
destination: {x: 9.0, y: 7.0}
robot: point
planner: {method: modified}
