iad_add_test(core_tests
  SOURCES
    acceleration_limits_test.cpp
    admittance_test.cpp
    command_limits_test.cpp
    controller_test.cpp
    dynamics_model_test.cpp
    enum_names_test.cpp
    fast_math_test.cpp
    filters_test.cpp
    force_conditioning_test.cpp
    jerk_limiter_test.cpp
    no_allocation_test.cpp
    safety_functions_test.cpp
    velocity_controllers_test.cpp
    velocity_saturation_test.cpp
    virtual_limits_test.cpp
  LIBS iad::core)
