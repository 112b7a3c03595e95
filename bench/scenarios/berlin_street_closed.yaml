# A street closed while driving: the robot takes the narrow street of berlin_narrow_oncoming.yaml
# south; at t = 4 s a barrier (road works) appears across it at y = 45 m. The robot sees it only
# from then (appears_at_s) and must turn back and take the next street east (x about 23-25 m).
map: Berlin_1_512
model: second_order
start: [19.8, 49.5, -1.45, 0.0, 0.0]
goal: {x_m: 21.8, y_m: 39.6, tolerance_m: 0.5}
replan_period_s: 0.5
budget_ms: 200
deadline_ms: 400
duration_limit_s: 120
prediction: perfect
safety_margin_m: 0.1
seed: 31
obstacles:
  - id: roadworks
    polygon:
      vertices:
        - {x_m: 19.0, y_m: 44.7}
        - {x_m: 22.4, y_m: 44.7}
        - {x_m: 22.4, y_m: 45.3}
        - {x_m: 19.0, y_m: 45.3}
    appears_at_s: 4.0
