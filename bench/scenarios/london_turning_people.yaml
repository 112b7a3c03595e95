# People who turn, on London_1_512 with the first-order robot (generated: lcplan drive-scenarios
# --map London_1_512 --model first_order --count 2 --seed 8 --turn-share 1 --people-min 5
# --people-max 8, the second): every person walks along the street first and turns to cross the
# route; constant_velocity prediction gets each of them wrong before the turn.
map: London_1_512
model: first_order
planner: dirt_ma
start: [27.83652134, 6.456126452, -2.870545638]
goal: {x_m: 41.41441045, y_m: 13.44780782, tolerance_m: 0.5}
replan_period_s: 0.5
budget_ms: 200
duration_limit_s: 81
prediction: perfect
switch_margin: 0
safety_margin_m: 0.1
actuation_noise: 0
seed: 8001
reference_duration_s: 27
obstacles:
  - id: turner0
    disc: {x_m: 32.39888393, y_m: 17.65835536, radius_m: 0.3}
    path:
      points:
        - {t_s: 6.910513659, x_m: 32.39888393, y_m: 17.65835536}
        - {t_s: 9.395565821, x_m: 30.11312151, y_m: 15.71534477}
        - {t_s: 14.2, x_m: 33.86960866, y_m: 11.2962041}
        - {t_s: 19.00443418, x_m: 37.62609582, y_m: 6.877063427}
  - id: turner1
    disc: {x_m: 30.94461709, y_m: 7.781440377, radius_m: 0.3}
    path:
      points:
        - {t_s: 11.02210531, x_m: 30.94461709, y_m: 7.781440377}
        - {t_s: 15.31236091, x_m: 35.65247428, y_m: 11.16907683}
        - {t_s: 16.2, x_m: 34.95158398, y_m: 12.14311625}
        - {t_s: 20.4902556, x_m: 31.56394753, y_m: 16.85097343}
  - id: turner2
    disc: {x_m: 31.21230758, y_m: 11.64408369, radius_m: 0.3}
    path:
      points:
        - {t_s: 13.27906516, x_m: 31.21230758, y_m: 11.64408369}
        - {t_s: 18.37092934, x_m: 36.20481192, y_m: 14.5961847}
        - {t_s: 19.6, x_m: 36.91738803, y_m: 13.39109744}
        - {t_s: 24.69186418, x_m: 39.86948904, y_m: 8.398593099}
  - id: turner3
    disc: {x_m: 30.73403355, y_m: 12.04049376, radius_m: 0.3}
    path:
      points:
        - {t_s: 13.15530267, x_m: 30.73403355, y_m: 12.04049376}
        - {t_s: 17.72443658, x_m: 35.71884895, y_m: 15.0055596}
        - {t_s: 19.3, x_m: 36.74128545, y_m: 13.28665773}
        - {t_s: 23.86913391, x_m: 39.70635128, y_m: 8.301842332}
  - id: turner4
    disc: {x_m: 30.73403355, y_m: 12.04049376, radius_m: 0.3}
    path:
      points:
        - {t_s: 12.29430974, x_m: 30.73403355, y_m: 12.04049376}
        - {t_s: 17.50366916, x_m: 35.71884895, y_m: 15.0055596}
        - {t_s: 19.3, x_m: 36.74128545, y_m: 13.28665773}
        - {t_s: 24.50935942, x_m: 39.70635128, y_m: 8.301842332}
