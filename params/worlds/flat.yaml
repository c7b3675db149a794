# MAVI's default simulated world: a 20 m x 15 m flat (scripts/make_world.py draws it).
# map_server format; the flat's lower-left corner is at (0, 0) in `map`.
image: flat.pgm
resolution: 0.05
origin: [-0.5, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
# What the cameras see (MAVI's own key; map_server ignores it): furniture at its height and colour.
# Elsewhere obstacles are 2.5 m walls.
regions:
  - {name: bed, box: [1.0, 1.0, 3.0, 3.0], wall_height: 0.55, colour: [90, 110, 170]}
  - {name: wardrobe, box: [4.5, 0.1, 5.8, 0.7], wall_height: 2.0, colour: [140, 100, 60]}
  - {name: bathroom cabinet, box: [10.0, 0.1, 12.0, 0.5], wall_height: 0.9, colour: [230, 230, 235]}
  - {name: bath tub, box: [7.0, 4.0, 8.0, 5.5], wall_height: 0.6, colour: [240, 240, 245]}
  - {name: desk, box: [14.0, 1.0, 16.0, 1.8], wall_height: 0.75, colour: [150, 110, 70]}
  - {name: bookshelf, box: [18.8, 0.1, 19.9, 3.0], wall_height: 1.9, colour: [120, 80, 50]}
  - {name: sofa, box: [2.0, 12.0, 5.0, 13.0], wall_height: 0.8, colour: [150, 50, 50]}
  - {name: dining table, box: [7.0, 10.0, 9.0, 11.5], wall_height: 0.75, colour: [170, 130, 80]}
  - {name: sideboard, box: [0.1, 14.4, 1.5, 14.9], wall_height: 0.9, colour: [110, 80, 60]}
  - {name: kitchen counter, box: [14.0, 14.3, 19.5, 14.9], wall_height: 0.9, colour: [200, 200, 190]}
  - {name: kitchen island, box: [15.0, 10.0, 17.0, 11.0], wall_height: 0.9, colour: [190, 190, 180]}
  - {name: fridge and cupboards, box: [19.3, 8.5, 19.9, 12.0], wall_height: 2.0, colour: [235, 235, 235]}
