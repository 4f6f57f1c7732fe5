start: &here {x: 1, y: 1, theta: 0}
destination: {x: 2, y: 2}
map:
  source: geometry
  shapes:
    - &c {circle: {x: 5, y: 5, radius: 1}}
    - *c
boundaries: [{points: [[0, 0], [10, 0]]}]
