# The paper's comparison (paper.yaml) at a scale a 2-core machine finishes in about 15-20 minutes:
# the same maps, planners and blossom sizes 1, 8 and 32, both robots, but 3 problems per map,
# 2 seeds and 4 s per run: 2 x 3 x 3 x 2 x 12 = 432 runs, 18 minutes at 2 runs in flight (two
# 1-slot servers on a busy 2-core machine; docs/results.md).
#
#   build/bin/lcplan-server --listen 127.0.0.1:50061 --max-inflight 1 &
#   build/bin/lcplan-server --listen 127.0.0.1:50062 --max-inflight 1 &
#   build/bin/lcplan experiment run --server 127.0.0.1:50061,127.0.0.1:50062 \
#       --config bench/experiments/quick.yaml --out quick-runs --ompl-log quick-runs/ompl.log
#   build/bin/lcplan experiment report --in quick-runs
#
# Keys as in paper.yaml.
name: quick
map_dir: data/maps
maps: [Berlin_1_512, London_1_512, Boston_1_512]
robots: [first_order, second_order]
planners:
  - {name: dirt_rand, blossom: [1, 8, 32]}
  - {name: dirt_lc, blossom: [1, 8, 32]}
  - {name: dirt_ma, blossom: [1, 8, 32]}
  - sst
  - rrt
  - rrt_lc
seeds: 2
budget_ms: 4000
max_iterations: 0
inflight: 0
problems_per_map: 3
problems_file: problems.yaml
