lcplan_benchmark(lcplan-bench-map SOURCES map_bench.cc DEPS lcplan_bundle)
lcplan_benchmark(lcplan-bench-ma-weight SOURCES ma_weight.cc DEPS lcplan_bundle lcplan_jsonl)
