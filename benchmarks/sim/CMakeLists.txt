iad_add_benchmark(sim_benchmark SOURCES sim_benchmark.cpp LIBS iad::sim)
