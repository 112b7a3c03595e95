# lcplan-fuzz-experiment-config resolves problems_file here. The maps and counts of
# bench/experiments/problems.yaml (10 per map), rounded to 0.1 m, optional fields on one per map:
# parsed on every execution that names it, the shipped 7 kB file was most of the target's time.
problems:
  Berlin_1_512:
    - {start: [14.6, 38.3, -0.3], goal: [15.7, 16.5], tolerance_m: 0.5, lower_bound_s: 34.1, bottleneck_clearance_m: 0.85}
    - {start: [32.7, 45], goal: [2.2, 44.4]}
    - {start: [13.7, 48.9], goal: [14.7, 21]}
    - {start: [34, 15.8], goal: [41.2, 37.9]}
    - {start: [21, 6.4], goal: [43.8, 44.6]}
    - {start: [33.7, 37], goal: [2.4, 26.3]}
    - {start: [10.8, 16.5], goal: [47.4, 29.6]}
    - {start: [24.8, 46.5], goal: [29.7, 25.1]}
    - {start: [36.4, 32.3], goal: [31.4, 3]}
    - {start: [3.3, 9.5], goal: [30.2, 45.6]}
  London_1_512:
    - {start: [14.6, 38.3, -0.3], goal: [15.7, 16.5], tolerance_m: 0.5, lower_bound_s: 30.1, bottleneck_clearance_m: 1.88}
    - {start: [34, 15.8], goal: [41.2, 37.9]}
    - {start: [21, 6.4], goal: [43.8, 44.6]}
    - {start: [21, 38.5], goal: [36.1, 4.3]}
    - {start: [29.2, 11.9], goal: [35.8, 41.2]}
    - {start: [9.5, 23.9], goal: [36.1, 0.9]}
    - {start: [33.7, 3.1], goal: [41.3, 46.9]}
    - {start: [50.7, 23.1], goal: [45.8, 50.1]}
    - {start: [47.4, 24.6], goal: [18.9, 46.9]}
    - {start: [0.8, 37.1], goal: [21.1, 28.1]}
  Boston_1_512:
    - {start: [5.8, 6.1, -2.7], goal: [35.6, 33.2], tolerance_m: 0.5, lower_bound_s: 59.1, bottleneck_clearance_m: .inf}
    - {start: [30.6, 45.5], goal: [2, 14.5]}
    - {start: [45.3, 13.4], goal: [1, 25.9]}
    - {start: [39.1, 50.5], goal: [24.9, 12.6]}
    - {start: [13.7, 48.9], goal: [14.7, 21]}
    - {start: [36.8, 33.2], goal: [4.8, 5.2]}
    - {start: [21, 6.4], goal: [43.8, 44.6]}
    - {start: [2.8, 24.1], goal: [1.2, 45.2]}
    - {start: [10.8, 16.5], goal: [47.4, 29.6]}
    - {start: [13.9, 23.2], goal: [10.9, 2.5]}
