# A small office floor (20 m x 10 m) in ROS map_server format, for README's "Your map":
#   build/bin/lcplan-prep bundle examples/maps/floor2.yaml --radius-m 0.25 -o floor2.lcmap
# A corridor (y 1.5..3.5) with rooms on both sides; the grey patch in the upper left room is
# unknown (unmapped), which the planner counts as blocked.
image: floor2.pgm
resolution: 0.05
origin: [-4.0, -3.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
