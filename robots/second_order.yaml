# The shipped second-order robot (models/second_order.lcm): a differential drive whose controls
# are wheel accelerations; the wheel speeds are part of the state and clamped to their bound.
# These values are core/dynamics' defaults; training from this file gives the same dataset and
# model as `lcplan-train datagen --system second_order`.
#
#   lcplan-train datagen --robot robots/second_order.yaml --origins 144 -o second_order.lcd
name: second_order
system: second_order       # first_order (controls: wheel speeds) | second_order (accelerations)
track_width_m: 0.6         # distance between the wheels: omega = (v_r - v_l) / track_width_m
wheel_speed_max_mps: 0.7   # wheel speeds are clamped to [-0.7, 0.7] m/s
wheel_accel_max_mps2: 0.2  # |a_l|, |a_r| <= 0.2 m/s^2: the control bounds
step_s: 0.1                # propagation step, seconds; durations are whole steps
min_steps: 5               # shortest control duration: 5 steps = 0.5 s
max_steps: 50              # longest: 50 steps = 5 s
footprint_radius_m: 0.3    # disc footprint; bundle maps with lcplan-prep bundle --radius-m 0.3
