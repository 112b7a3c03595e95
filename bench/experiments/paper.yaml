# The paper's protocol (Karten et al., MLMP/ICRA 2021, "Application to Motion Planning"): the
# Berlin, London and Boston _1_512 city maps, 10 problems each, DIRT with random controls
# (dirt_rand), with the learned controller and sample-based expansion (dirt_lc) and with the
# learned controller and medial-axis expansion (dirt_ma) at blossom 1, 8 and 32, plus OMPL's SST
# and RRT and RRT with the learned controller (rrt_lc); 30 seeds; 60 s per run; both robots.
#
# Size: 2 robots x 3 maps x 10 problems x 30 seeds x 12 planner settings = 21,600 runs of 60 s
# (RRT and rrt_lc stop at their first solution, so somewhat less) = 360 plan-slot-hours: 180
# server-hours of a 2-slot replica (--max-inflight 2), e.g. 16 replicas for about 11.5 hours.
#
#   build/bin/lcplan experiment run --server dns:///lcplan-headless.planning.svc.cluster.local:50051 \
#       --config bench/experiments/paper.yaml --out paper-runs --inflight 32 --ompl-log paper-runs/ompl.log
#   build/bin/lcplan experiment report --in paper-runs
#
# Every key (see also quick.yaml):
name: paper
# The NAME.map files the client re-checks every returned trajectory against (relative to the
# working directory).
map_dir: data/maps
maps: [Berlin_1_512, London_1_512, Boston_1_512]
# Controller model names, as `lcplan models` lists them; each fixes its robot.
robots: [first_order, second_order]
# A planner name, or {name, blossom: [sizes], params: {name: value}} (blossom 0 or absent: the
# planner's default; params as `lcplan plan --param`, refused by the server, which stops the
# experiment, when the planner does not declare them; each runs.jsonl line records its params).
planners:
  - {name: dirt_rand, blossom: [1, 8, 32]}
  - {name: dirt_lc, blossom: [1, 8, 32]}
  - {name: dirt_ma, blossom: [1, 8, 32]}
  - sst
  - rrt
  - rrt_lc
# N means seeds 1..N; a list names them.
seeds: 30
budget_ms: 60000
# Iteration cap per run (0: none; with a cap, results do not depend on the machine's speed).
max_iterations: 0
# Runs in flight (0: --inflight, else one per listed server). Set it to the servers' total
# --max-inflight; more only collects RESOURCE_EXHAUSTED back-offs.
inflight: 0
# The first N problems of each map's list (0: all).
problems_per_map: 10
# Start/goal lists per map, written by the in-process benchmark's seeded problem generator:
#   build/bin/lcplan-plan-bench --maps data/maps --map Berlin_1_512,Boston_1_512,London_1_512 \
#       --problems 10 --problems-yaml bench/experiments/problems.yaml
# (`problems:` inline works too: map name -> list of {start: [x, y, theta], goal: [x, y],
# tolerance_m, lower_bound_s, bottleneck_clearance_m}.)
problems_file: problems.yaml
