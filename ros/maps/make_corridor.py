#!/usr/bin/env python3
"""Writes corridor.pgm and corridor.yaml (ROS map_server format) next to this script.

The same L-shaped hallway as scenarios/corridor.yaml, 12 x 10 m: free for x in [0, 10], y in [1, 3] (the first
leg, open to the map's west edge) and for x in [8, 10], y in [1, 9] (the second leg, closed at its north end);
every other cell is occupied. A cell is free when its centre lies in the free region; every wall lies on a cell
edge at this resolution, so the occupied cells are exactly the ones the geometry scenario rasterises.

Run once: python3 ros/maps/make_corridor.py. Only its output is meant to change the map.
"""

import os

RESOLUTION = 0.02  # [m/cell], as scenarios/corridor.yaml rasterises it
WIDTH_M, HEIGHT_M = 12.0, 10.0
FREE = [  # (x0, y0, x1, y1) [m]
    (0.0, 1.0, 10.0, 3.0),
    (8.0, 1.0, 10.0, 9.0),
]
FREE_PIXEL, OCCUPIED_PIXEL = 254, 0  # map_saver's values for free and occupied


def is_free(x, y):
    return any(x0 <= x <= x1 and y0 <= y <= y1 for x0, y0, x1, y1 in FREE)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    width = round(WIDTH_M / RESOLUTION)
    height = round(HEIGHT_M / RESOLUTION)
    rows = []
    for row in range(height):  # row 0 is the picture's top: the largest y
        j = height - 1 - row
        y = (j + 0.5) * RESOLUTION
        rows.append(bytes(FREE_PIXEL if is_free((i + 0.5) * RESOLUTION, y) else OCCUPIED_PIXEL
                          for i in range(width)))
    with open(os.path.join(here, "corridor.pgm"), "wb") as f:
        f.write(b"P5\n# tentacles corridor: L-shaped 2 m hallway, 12 x 10 m at 0.02 m/cell\n")
        f.write(f"{width} {height}\n255\n".encode())
        f.write(b"".join(rows))
    with open(os.path.join(here, "corridor.yaml"), "w") as f:
        f.write("# The L-shaped hallway of scenarios/corridor.yaml (written by make_corridor.py)\n"
                "image: corridor.pgm\n"
                f"resolution: {RESOLUTION}\n"
                "origin: [0.0, 0.0, 0.0]\n"
                "negate: 0\n"
                "occupied_thresh: 0.65\n"
                "free_thresh: 0.196\n"
                "mode: trinary\n")


if __name__ == "__main__":
    main()
