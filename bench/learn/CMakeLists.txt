# Arg 1 = first order, 2 = second order (inference); datagen Arg = threads.
lcplan_benchmark(lcplan-bench-learn SOURCES learn_bench.cc DEPS lcplan_learn lcplan_train)
