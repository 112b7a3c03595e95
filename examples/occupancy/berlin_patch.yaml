# A local occupancy patch (a robot's local costmap) on Berlin_1_512, map_server style:
#   lcplan plan ... --occupancy examples/occupancy/berlin_patch.yaml
# 4 m x 2 m at 0.05 m, its lower-left corner at (18, 12.5) in the map's frame: a parked car
# (occupied) and a strip the sensor did not see (unknown: blocked too).
image: berlin_patch.pgm
resolution: 0.05
origin: [18.0, 12.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
