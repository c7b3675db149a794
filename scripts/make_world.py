#!/usr/bin/env python3
"""Writes params/worlds/flat.pgm: the simulator's default world, a 20 m x 15 m flat.

Rooms below a corridor (bedroom, bathroom, study), a living room and a kitchen above it, doors of
0.9-1.0 m, furniture-sized obstacles, and a loop (corridor -> living room -> kitchen -> corridor)
so that SLAM has something to close. 0.05 m per pixel, the flat's lower-left corner at (0, 0) m,
0.5 m of unknown margin around it. Deterministic: run it again to regenerate the same file.
"""
import os

RES = 0.05
MARGIN = 0.5
W_M, H_M = 20.0, 15.0
WALL = 0.1
FREE, OCCUPIED, UNKNOWN = 254, 0, 205

width = int(round((W_M + 2 * MARGIN) / RES))
height = int(round((H_M + 2 * MARGIN) / RES))
img = [[UNKNOWN] * width for _ in range(height)]


def fill(x0, y0, x1, y1, value):
    """Fills the rectangle [x0, x1] x [y0, y1] (metres, flat coordinates)."""
    c0 = int(round((x0 + MARGIN) / RES))
    c1 = int(round((x1 + MARGIN) / RES))
    r0 = int(round((y0 + MARGIN) / RES))
    r1 = int(round((y1 + MARGIN) / RES))
    for r in range(max(r0, 0), min(r1, height)):
        row = height - 1 - r  # image row 0 is the top
        for c in range(max(c0, 0), min(c1, width)):
            img[row][c] = value


def wall_h(y, x0, x1, doors=()):
    """A horizontal wall at y from x0 to x1, with door openings (start, end)."""
    xs = [x0] + [v for d in doors for v in d] + [x1]
    for a, b in zip(xs[0::2], xs[1::2]):
        fill(a, y - WALL / 2, b, y + WALL / 2, OCCUPIED)


def wall_v(x, y0, y1, doors=()):
    ys = [y0] + [v for d in doors for v in d] + [y1]
    for a, b in zip(ys[0::2], ys[1::2]):
        fill(x - WALL / 2, a, x + WALL / 2, b, OCCUPIED)


fill(0, 0, W_M, H_M, FREE)
# Outer walls.
wall_h(0, 0, W_M)
wall_h(H_M, 0, W_M)
wall_v(0, 0, H_M)
wall_v(W_M, 0, H_M)
# The corridor, 1.5 m wide, between y = 6.5 and y = 8.
wall_h(6.5, 0, W_M, doors=[(3.0, 3.9), (9.0, 9.9), (15.5, 16.4)])
wall_h(8.0, 0, W_M, doors=[(2.0, 3.0), (17.0, 18.0)])
# Bedroom | bathroom | study below it.
wall_v(6.0, 0, 6.5)
wall_v(13.0, 0, 6.5)
# Living room | kitchen above it, joined by a door: the loop.
wall_v(12.0, 8.0, H_M, doors=[(11.0, 12.0)])
# Furniture.
fill(1.0, 1.0, 3.0, 3.0, OCCUPIED)      # bed
fill(4.5, 0.1, 5.8, 0.7, OCCUPIED)      # wardrobe
fill(10.0, 0.1, 12.0, 0.5, OCCUPIED)    # bathroom cabinet
fill(7.0, 4.0, 8.0, 5.5, OCCUPIED)      # bath tub
fill(14.0, 1.0, 16.0, 1.8, OCCUPIED)    # desk
fill(18.8, 0.1, 19.9, 3.0, OCCUPIED)    # bookshelf
fill(2.0, 12.0, 5.0, 13.0, OCCUPIED)    # sofa
fill(7.0, 10.0, 9.0, 11.5, OCCUPIED)    # dining table
fill(0.1, 14.4, 1.5, 14.9, OCCUPIED)    # sideboard
fill(14.0, 14.3, 19.5, 14.9, OCCUPIED)  # kitchen counter
fill(15.0, 10.0, 17.0, 11.0, OCCUPIED)  # kitchen island
fill(19.3, 8.5, 19.9, 12.0, OCCUPIED)   # fridge and cupboards

out = os.path.join(os.path.dirname(__file__), "..", "params", "worlds", "flat.pgm")
with open(out, "wb") as f:
    f.write(b"P5\n# MAVI default world, scripts/make_world.py\n%d %d\n255\n" % (width, height))
    for row in img:
        f.write(bytes(row))
print(f"wrote {out}: {width}x{height} px at {RES} m")
