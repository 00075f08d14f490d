iad_add_test(experiments_tests SOURCES reproduce_test.cpp shaping_test.cpp LIBS iad::experiments)
