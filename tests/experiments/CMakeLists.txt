iad_add_test(experiments_tests SOURCES jerk_delay_test.cpp reproduce_test.cpp shaping_test.cpp
  LIBS iad::experiments)
