# README's "Your robot, your map": a smaller, faster first-order robot than the shipped ones.
#   make models ROBOT=examples/robots/quick.yaml     -> models/quick.lcm
name: quick                 # becomes the model's robot name
system: first_order         # first_order (wheel-speed controls) | second_order (accelerations)
track_width_m: 0.4
wheel_speed_max_mps: 1.0
# wheel_accel_max_mps2: 0.5 # second_order only
step_s: 0.1
min_steps: 5                # control durations: 5..50 steps of step_s
max_steps: 50
footprint_radius_m: 0.25    # disc footprint; map bundles must be prepared for this radius
