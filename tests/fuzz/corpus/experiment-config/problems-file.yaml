# problems_file resolves against tests/fuzz/client/experiment_config in the fuzzer
maps: [Berlin_1_512]
robots: [second_order]
planners: [rrt, {name: dirt_lc, blossom: 8}]
seeds: 1
problems_per_map: 2
problems_file: problems.yaml
