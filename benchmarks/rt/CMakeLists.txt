iad_add_benchmark(rt_benchmark SOURCES ring_benchmark.cpp LIBS iad::rt)
