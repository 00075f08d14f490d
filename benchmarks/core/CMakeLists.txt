iad_add_benchmark(core_benchmark SOURCES controller_benchmark.cpp jerk_limiter_benchmark.cpp
  LIBS iad::core)
