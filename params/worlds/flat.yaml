# MAVI's default simulated world: a 20 m x 15 m flat (scripts/make_world.py draws it).
# map_server format; the flat's lower-left corner is at (0, 0) in `map`.
image: flat.pgm
resolution: 0.05
origin: [-0.5, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
