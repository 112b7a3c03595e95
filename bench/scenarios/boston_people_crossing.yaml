# People crossing a Boston street (generated: lcplan drive-scenarios --map Boston_1_512 --model
# second_order --count 2 --seed 7, the second): eight people, each reaching the route when the
# obstacle-free plan (reference_duration_s) would be there; some walk beside it first and turn.
map: Boston_1_512
model: second_order
planner: dirt_ma
start: [14.3196999, 8.255726929, 0.391034268, 0, 0]
goal: {x_m: 40.18259463, y_m: 7.366589567, tolerance_m: 0.5}
replan_period_s: 0.5
budget_ms: 200
duration_limit_s: 139.5
prediction: perfect
switch_margin: 0
safety_margin_m: 0.1
actuation_noise: 0
seed: 7001
reference_duration_s: 46.5
obstacles:
  - id: walker0
    disc: {x_m: 24.05506346, y_m: 11.39735444, radius_m: 0.3}
    path:
      points:
        - {t_s: 16.75939236, x_m: 24.05506346, y_m: 11.39735444}
        - {t_s: 17.7, x_m: 23.73828765, y_m: 12.34585488}
        - {t_s: 19.7693368, x_m: 23.04138087, y_m: 14.43255585}
  - id: turner1
    disc: {x_m: 29.99919641, y_m: 8.474014691, radius_m: 0.3}
    path:
      points:
        - {t_s: 20.4282517, x_m: 29.99919641, y_m: 8.474014691}
        - {t_s: 23.70706292, x_m: 27.06283303, y_m: 11.47697492}
        - {t_s: 24.8, x_m: 28.06381978, y_m: 12.45576271}
        - {t_s: 28.07881123, x_m: 31.06678, y_m: 15.39212609}
  - id: turner2
    disc: {x_m: 32.65974673, y_m: 8.390341569, radius_m: 0.3}
    path:
      points:
        - {t_s: 27.04064706, x_m: 32.65974673, y_m: 8.390341569}
        - {t_s: 29.14964014, x_m: 31.34116613, y_m: 10.15140523}
        - {t_s: 30.3, x_m: 30.38058595, y_m: 9.432179445}
        - {t_s: 35.86007266, x_m: 25.73778177, y_m: 5.955921504}
  - id: turner3
    disc: {x_m: 32.07254619, y_m: 9.297640818, radius_m: 0.3}
    path:
      points:
        - {t_s: 17.90323525, x_m: 32.07254619, y_m: 9.297640818}
        - {t_s: 22.33118463, x_m: 26.78985108, y_m: 11.69203686}
        - {t_s: 23.4, x_m: 27.36780875, y_m: 12.96717016}
        - {t_s: 27.82794938, x_m: 29.76220479, y_m: 18.24986527}
  - id: turner4
    disc: {x_m: 13.61592914, y_m: 10.94999047, radius_m: 0.3}
    path:
      points:
        - {t_s: 2.097391307, x_m: 13.61592914, y_m: 10.94999047}
        - {t_s: 4.548695653, x_m: 15.7590468, y_m: 12.42207971}
        - {t_s: 7, x_m: 17.23113603, y_m: 10.27896205}
        - {t_s: 7.942809364, x_m: 17.7973242, y_m: 9.454686031}
  - id: walker5
    disc: {x_m: 25.92011284, y_m: 14.66731422, radius_m: 0.3}
    path:
      points:
        - {t_s: 20.19388348, x_m: 25.92011284, y_m: 14.66731422}
        - {t_s: 21.4, x_m: 26.16475548, y_m: 13.08612796}
        - {t_s: 22.15382282, x_m: 26.31765713, y_m: 12.09788655}
  - id: turner6
    disc: {x_m: 23.03098357, y_m: 14.94451606, radius_m: 0.3}
    path:
      points:
        - {t_s: 16.1719903, x_m: 23.03098357, y_m: 14.94451606}
        - {t_s: 18.09721191, x_m: 24.9584069, y_m: 15.47840677}
        - {t_s: 20.6, x_m: 25.65246483, y_m: 12.97275643}
        - {t_s: 20.98504432, x_m: 25.75924297, y_m: 12.58727177}
  - id: walker7
    disc: {x_m: 32.10637792, y_m: 14.13478958, radius_m: 0.3}
    path:
      points:
        - {t_s: 22.86330095, x_m: 32.10637792, y_m: 14.13478958}
        - {t_s: 26.4, x_m: 28.7443473, y_m: 11.61749935}
        - {t_s: 27.41048544, x_m: 27.78376712, y_m: 10.89827357}
