iad_add_benchmark(core_benchmark SOURCES controller_benchmark.cpp jerk_limiter_benchmark.cpp
  variable_admittance_benchmark.cpp
  payload_estimation_benchmark.cpp
  LIBS iad::core)
add_executable(step_count step_count.cpp)
target_link_libraries(step_count PRIVATE iad::core iad_test_fixtures iad_options)
