# A street closed while driving: the robot drives south down a 4 m wide Berlin street (x about
# 22.7-26.8 m); at t = 4 s a barrier (road works) appears right across it at y = 22 m. The robot
# sees it only from then (appears_at_s) and must turn back north and take the street to the west
# (x about 19-20.5 m), around the block, to the goal south of the barrier. (An earlier version
# closed a street whose north end is the map's border: a dead end, with no way round.)
map: Berlin_1_512
model: second_order
start: [23.8, 29.0, -1.57, 0.0, 0.0]
goal: {x_m: 25.3, y_m: 16.0, tolerance_m: 0.5}
replan_period_s: 0.5
budget_ms: 200
deadline_ms: 400
duration_limit_s: 150
prediction: perfect
safety_margin_m: 0.1
seed: 31
obstacles:
  - id: roadworks
    polygon:
      vertices:
        - {x_m: 22.3, y_m: 21.7}
        - {x_m: 27.2, y_m: 21.7}
        - {x_m: 27.2, y_m: 22.3}
        - {x_m: 22.3, y_m: 22.3}
    appears_at_s: 4.0
