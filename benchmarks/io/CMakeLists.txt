iad_add_benchmark(io_benchmark SOURCES log_benchmark.cpp LIBS iad::io)
