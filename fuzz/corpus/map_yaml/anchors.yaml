t: &t 0.5
image: &i map.pgm
resolution: *t
origin: &o [1, 2, 3]
negate: True
occupied_thresh: 0.9
free_thresh: *t
alias_of_image: *i
