# A crowd crossing a Berlin street: the robot drives 20 m east along the open street at y = 44.5;
# eight people cross it north-south at the times the robot comes by. Map Berlin_1_512 (51.2 m
# square, origin at its bottom-left corner); every position is in free street space.
map: Berlin_1_512
model: second_order
start: [29.0, 44.5, 0.0, 0.0, 0.0]
goal: {x_m: 49.0, y_m: 44.5, tolerance_m: 0.5}
replan_period_s: 0.5
budget_ms: 200
deadline_ms: 400
duration_limit_s: 120
prediction: perfect
safety_margin_m: 0.1
seed: 11
obstacles:
  - id: p1
    disc: {x_m: 33.0, y_m: 46.0, radius_m: 0.3}
    path: {points: [{t_s: 4.0, x_m: 33.0, y_m: 46.0}, {t_s: 7.5, x_m: 33.5, y_m: 42.5}]}
  - id: p2
    disc: {x_m: 34.5, y_m: 42.6, radius_m: 0.3}
    path: {points: [{t_s: 6.0, x_m: 34.5, y_m: 42.6}, {t_s: 9.0, x_m: 34.5, y_m: 46.0}]}
  - id: p3
    disc: {x_m: 36.0, y_m: 46.0, radius_m: 0.3}
    path: {points: [{t_s: 8.0, x_m: 36.0, y_m: 46.0}, {t_s: 11.0, x_m: 37.0, y_m: 42.5}]}
  - id: p4
    disc: {x_m: 38.0, y_m: 43.0, radius_m: 0.3}
    path: {points: [{t_s: 10.0, x_m: 38.0, y_m: 43.0}, {t_s: 13.0, x_m: 38.5, y_m: 46.0}]}
  - id: p5
    disc: {x_m: 43.5, y_m: 46.2, radius_m: 0.3}
    path: {points: [{t_s: 14.0, x_m: 43.5, y_m: 46.2}, {t_s: 18.0, x_m: 44.0, y_m: 42.8}]}
  - id: p6
    disc: {x_m: 45.0, y_m: 42.8, radius_m: 0.3}
    path: {points: [{t_s: 16.0, x_m: 45.0, y_m: 42.8}, {t_s: 19.5, x_m: 45.5, y_m: 45.8}]}
  - id: p7
    disc: {x_m: 46.8, y_m: 46.0, radius_m: 0.3}
    path: {points: [{t_s: 19.0, x_m: 46.8, y_m: 46.0}, {t_s: 22.5, x_m: 46.8, y_m: 43.2}]}
  - id: p8
    disc: {x_m: 41.0, y_m: 45.5, radius_m: 0.3}
    velocity: {vx_mps: -0.5, vy_mps: 0.0}
