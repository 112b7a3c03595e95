# A person walking towards the robot in a narrow street: the robot drives south down a 2.5 m
# wide street of Berlin_1_512 (x about 19-22 m, y 40-50 m) while a person walks up it towards
# it at 1 m/s. They can pass (2.5 m less two 0.3 m discs and the margins leaves about 1 m), or
# the robot waits at the side.
map: Berlin_1_512
model: second_order
start: [19.8, 49.5, -1.45, 0.0, 0.0]
goal: {x_m: 21.8, y_m: 39.6, tolerance_m: 0.5}
replan_period_s: 0.5
budget_ms: 200
deadline_ms: 400
duration_limit_s: 90
prediction: perfect
safety_margin_m: 0.1
seed: 21
obstacles:
  - id: oncoming
    disc: {x_m: 21.4, y_m: 40.5, radius_m: 0.3}
    path:
      points:
        - {t_s: 2.0, x_m: 21.4, y_m: 40.5}
        - {t_s: 6.5, x_m: 20.8, y_m: 45.0}
        - {t_s: 11.5, x_m: 19.9, y_m: 50.3}
