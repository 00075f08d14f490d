iad_add_test(sim_tests
  SOURCES
    closed_loop_test.cpp
    device_test.cpp
    operators_test.cpp
    plant_test.cpp
  LIBS iad::sim)
