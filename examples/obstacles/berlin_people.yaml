# Request obstacles on Berlin_1_512 (51.2 m square, origin at its bottom-left corner), for
#   lcplan plan --map Berlin_1_512 --model second_order --start 28.35,48.65,-1.75,0,0 \
#     --goal 21.45,11.15 --obstacles examples/obstacles/berlin_people.yaml --png people.png --check
# Fields as in planner.proto's PlanRequest (obstacles, safety_margin_m); times are seconds on
# the request's clock (t = 0 is the start state's time). Everything here lies in free street space.
safety_margin_m: 0.1
obstacles:
  - id: kiosk                      # static disc near the start
    disc: {x_m: 32.0, y_m: 46.0, radius_m: 0.6}
  - id: roadworks                  # static box near the goal
    polygon:
      vertices:
        - {x_m: 24.0, y_m: 8.6}
        - {x_m: 26.0, y_m: 8.6}
        - {x_m: 26.0, y_m: 9.6}
        - {x_m: 24.0, y_m: 9.6}
  - id: walker                     # a person walking west at 0.4 m/s from t = 0
    disc: {x_m: 37.0, y_m: 10.6, radius_m: 0.3}
    velocity: {vx_mps: -0.4, vy_mps: 0.0}
  - id: jogger                     # a person on a timed path; held at its last point afterwards
    disc: {x_m: 36.0, y_m: 50.5, radius_m: 0.3}
    path:
      points:
        - {t_s: 0.0, x_m: 36.0, y_m: 50.5}
        - {t_s: 5.0, x_m: 30.5, y_m: 48.0}
        - {t_s: 8.0, x_m: 30.0, y_m: 45.0}
        - {t_s: 13.0, x_m: 35.0, y_m: 44.8}
        - {t_s: 16.0, x_m: 37.5, y_m: 46.0}
