iad_add_test(rt_tests
  SOURCES
    inplace_function_test.cpp
    rt_loop_test.cpp
    spsc_ring_test.cpp
    timing_stats_test.cpp
  LIBS iad::rt)
