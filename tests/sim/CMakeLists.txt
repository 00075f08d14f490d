iad_add_test(sim_tests
  SOURCES
    closed_loop_test.cpp
    device_test.cpp
    drive_quick_stop_test.cpp
    fault_injector_test.cpp
    fault_parse_test.cpp
    operators_test.cpp
    plant_test.cpp
  LIBS iad::sim)

# fault injection against the shipped config (needs io to read it)
iad_add_test(sim_fault_tests SOURCES fault_test.cpp safety_closed_loop_test.cpp payload_estimation_test.cpp
             variable_admittance_closed_loop_test.cpp push_release_test.cpp quick_stop_test.cpp
             weight_axis_test.cpp
             LIBS iad::sim iad::io)
iad_add_test(sim_hostile_tests SOURCES hostile_test.cpp LIBS iad::sim iad::io)
# the input check (encoder glitches, force beyond its range, a lost axis) in the closed loop
iad_add_test(sim_input_tests SOURCES input_closed_loop_test.cpp LIBS iad::sim iad::io)
# the force sensor's offset and drift (ForceBias) in the closed loop
iad_add_test(sim_force_bias_tests SOURCES force_bias_closed_loop_test.cpp LIBS iad::sim iad::io)
# the linear model of the coupled loop (check-config's advisory)
iad_add_test(sim_coupled_tests SOURCES coupled_stability_test.cpp LIBS iad::sim iad::io)
# a stiff arm and the stability function in the closed loop
iad_add_test(sim_stiff_arm_tests SOURCES stiff_arm_test.cpp LIBS iad::sim iad::io)
