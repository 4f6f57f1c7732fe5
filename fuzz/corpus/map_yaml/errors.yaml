image: map.pgm
resolution: .nan
origin: [1, 2]
negate: maybe
occupied_thresh: 0.65
free_thresh: 0.7
resolution: 0.1
