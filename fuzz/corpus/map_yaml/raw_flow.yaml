{image: /abs/map.png, resolution: 1e-3, origin: [0, 0, 0], negate: false, occupied_thresh: 1, free_thresh: 0, mode: raw}
