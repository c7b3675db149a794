# The filter's parameters for localization in a saved map (mavi::Mapping with map_file; give it
# slam_file: localization.yaml). As slam.yaml, but every scan is an update: in a fixed map an
# update only re-matches the scan, and between updates the pose drifts with the odometry and
# keeps what the last match got wrong. Along the flat's corridor that was 4-7 cm, which is the
# error across the side doors; and a base held still at a door frame (by the collision monitor)
# never moved 0.2 m to be corrected. Measured on navigation_sim_test: README, "Navigation".
resolution: 0.05
particles: 30
linear_update: 0.0
angular_update: 0.0
# The flat's map is the simulator's world, drawn with solid cells: its walls' surfaces are on the
# cells' edges, half a cell before where the matcher pulls the end points (rbpf_slam.hpp). Without
# this the localization was 2-3 cm off beside the side doors, 1 cm with it (navigation_sim_test).
# Localizing in a map the filter made itself, leave it at 0.
match_range_offset: 0.025
# Every scan is an update, matched to the map itself: the laser odometry (rbpf_slam.hpp) would
# match it once more to a map of the last scans, and gives nothing the update does not.
laser_odometry: false
