# The shipped first-order robot (models/first_order.lcm): a differential drive whose controls are
# the wheel speeds themselves. These values are core/dynamics' defaults; training from this file
# gives the same dataset and model as `lcplan-train datagen --system first_order`.
#
#   lcplan-train datagen --robot robots/first_order.yaml -o first_order.lcd
name: first_order
system: first_order        # first_order (controls: wheel speeds) | second_order (accelerations)
track_width_m: 0.6         # distance between the wheels: omega = (v_r - v_l) / track_width_m
wheel_speed_max_mps: 0.7   # |v_l|, |v_r| <= 0.7 m/s: the control bounds
step_s: 0.1                # propagation step, seconds; durations are whole steps
min_steps: 5               # shortest control duration: 5 steps = 0.5 s
max_steps: 50              # longest: 50 steps = 5 s (3.5 m at full speed: an edge stays local)
footprint_radius_m: 0.3    # disc footprint; bundle maps with lcplan-prep bundle --radius-m 0.3
