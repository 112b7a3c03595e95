# The first-order robot with actuation noise (5 % of the wheel-speed bound) among people crossing
# a Boston street (generated: lcplan drive-scenarios --map Boston_1_512 --model first_order
# --count 1 --seed 9 --max-distance-m 25; actuation_noise set to 0.05 by hand).
map: Boston_1_512
model: first_order
planner: dirt_ma
start: [26.54817802, 25.57988166, -1.659136635]
goal: {x_m: 44.77288088, y_m: 42.38735167, tolerance_m: 0.5}
replan_period_s: 0.5
budget_ms: 200
duration_limit_s: 142.5
prediction: perfect
switch_margin: 0
safety_margin_m: 0.1
actuation_noise: 0.05
seed: 9000
reference_duration_s: 47.5
obstacles:
  - id: turner0
    disc: {x_m: 44.33579766, y_m: 37.93977609, radius_m: 0.3}
    path:
      points:
        - {t_s: 30.66549317, x_m: 44.33579766, y_m: 37.93977609}
        - {t_s: 31.59703829, x_m: 43.87103133, y_m: 37.05434272}
        - {t_s: 37, x_m: 38.73551778, y_m: 39.74998747}
        - {t_s: 42.40296171, x_m: 33.60000423, y_m: 42.44563221}
  - id: walker1
    disc: {x_m: 34.16704642, y_m: 33.75038179, radius_m: 0.3}
    path:
      points:
        - {t_s: 23.4093089, x_m: 34.16704642, y_m: 33.75038179}
        - {t_s: 24.6, x_m: 35.10629438, y_m: 32.71220393}
        - {t_s: 26.47108602, x_m: 36.58225547, y_m: 31.08078159}
  - id: walker2
    disc: {x_m: 34.39924964, y_m: 35.62500745, radius_m: 0.3}
    path:
      points:
        - {t_s: 25.21080606, x_m: 34.39924964, y_m: 35.62500745}
        - {t_s: 27, x_m: 36.28622972, y_m: 33.83634701}
        - {t_s: 30.9912788, x_m: 40.49564682, y_m: 29.84625832}
  - id: turner3
    disc: {x_m: 38.41835679, y_m: 39.27369282, radius_m: 0.3}
    path:
      points:
        - {t_s: 18.24697359, x_m: 38.41835679, y_m: 39.27369282}
        - {t_s: 23.94301666, x_m: 34.27575689, y_m: 35.21427586}
        - {t_s: 26.3, x_m: 35.95551563, y_m: 33.50009659}
        - {t_s: 29.83547501, x_m: 38.47515374, y_m: 30.92882769}
