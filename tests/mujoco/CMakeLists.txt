iad_add_test(mujoco_tests SOURCES mujoco_plant_test.cpp LIBS iad::mujoco iad::sim iad::io)
if(TARGET iadctl)
  iad_add_test(mujoco_cli_tests SOURCES mujoco_cli_test.cpp LIBS iad::io)
  add_dependencies(mujoco_cli_tests iadctl)
endif()
# the fault campaign of the safety functions, every case, on MuJoCo
iad_add_test(mujoco_fault_tests SOURCES ../sim/fault_test.cpp LIBS iad::mujoco iad::sim iad::io
             PREFIX "mujoco." DEFINES IAD_ENGINE_MUJOCO)
# the payload estimate's closed-loop figures, on MuJoCo
iad_add_test(mujoco_payload_tests SOURCES ../sim/payload_estimation_test.cpp
             LIBS iad::mujoco iad::sim iad::io PREFIX "mujoco." DEFINES IAD_ENGINE_MUJOCO)
# z under loads its model does not know (the brake's release, a sudden load), on MuJoCo
iad_add_test(mujoco_weight_tests SOURCES ../sim/weight_axis_test.cpp
             LIBS iad::mujoco iad::sim iad::io PREFIX "mujoco." DEFINES IAD_ENGINE_MUJOCO)
# the hard push and letting go, on MuJoCo
iad_add_test(mujoco_push_tests SOURCES ../sim/push_release_test.cpp LIBS iad::mujoco iad::sim iad::io
             PREFIX "mujoco." DEFINES IAD_ENGINE_MUJOCO)
# the drive's quick stop of a lost axis, judged on the plant, on MuJoCo
iad_add_test(mujoco_quick_stop_tests SOURCES ../sim/quick_stop_test.cpp LIBS iad::mujoco iad::sim iad::io
             PREFIX "mujoco." DEFINES IAD_ENGINE_MUJOCO)
# the force sensor's offset and drift, on MuJoCo
iad_add_test(mujoco_force_bias_tests SOURCES ../sim/force_bias_closed_loop_test.cpp
             LIBS iad::mujoco iad::sim iad::io PREFIX "mujoco." DEFINES IAD_ENGINE_MUJOCO)
# a stiff arm and the stability function, on MuJoCo
iad_add_test(mujoco_stiff_arm_tests SOURCES ../sim/stiff_arm_test.cpp
             LIBS iad::mujoco iad::sim iad::io PREFIX "mujoco." DEFINES IAD_ENGINE_MUJOCO)
# the input check's closed-loop figures, on MuJoCo
iad_add_test(mujoco_input_tests SOURCES ../sim/input_closed_loop_test.cpp
             LIBS iad::mujoco iad::sim iad::io PREFIX "mujoco." DEFINES IAD_ENGINE_MUJOCO)
