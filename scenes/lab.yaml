# An occupancy grid in the ROS map_server format: 40 x 40 cells of 0.025 m covering the unit
# square. Black (0) is occupied, white (254) free, grey (205) unknown, as map_saver writes them.
image: lab.pgm
resolution: 0.025
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
