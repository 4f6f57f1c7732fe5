# saved by map_saver
image: "maps/with space.pgm"  # quoted
resolution: 0.100000
origin: [-19.000000, -19.000000, 0.000000]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
extra: {ignored: [1, 2, {deep: true}]}
