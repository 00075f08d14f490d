add_library(iad_core
  acceleration_limits.cpp
  admittance.cpp
  brake_control.cpp
  command_limits.cpp
  controller.cpp
  controller_params.cpp
  dynamics_model.cpp
  filters.cpp
  input_check.cpp
  payload_estimator.cpp
  payload_supervisor.cpp
  power_stage.cpp
  release_hold.cpp
  variable_admittance.cpp
  jerk_limiter.cpp
  load_feedback.cpp
  multisine.cpp
  paper_params.cpp
  safe_limits.cpp
  safety_outcome.cpp
  safe_stop.cpp
  safety_detectors.cpp
  safety_monitor.cpp
  stability_guard.cpp
  force_bias.cpp
  force_conditioning.cpp
  validation.cpp
  velocity_controllers.cpp
  velocity_saturation.cpp
  virtual_limits.cpp
)
add_library(iad::core ALIAS iad_core)
target_include_directories(iad_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(iad_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:iad_options>)
target_compile_features(iad_core PUBLIC cxx_std_20)
