add_library(iad_sim
  faults.cpp
  drive_quick_stop.cpp
  coupled_stability.cpp
  excitation.cpp
  operators.cpp
  plant.cpp
  scenario.cpp
  simulated_device.cpp
)
add_library(iad::sim ALIAS iad_sim)
target_link_libraries(iad_sim PUBLIC iad::core PRIVATE $<BUILD_INTERFACE:iad_options>)
target_compile_features(iad_sim PUBLIC cxx_std_20)
