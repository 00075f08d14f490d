add_library(iad_io
  config.cpp
  csv_log.cpp
  files.cpp
  hardware_config.cpp
  json.cpp
  log_format.cpp
  replay.cpp
)
add_library(iad::io ALIAS iad_io)
set_source_files_properties(log_format.cpp PROPERTIES COMPILE_DEFINITIONS IADCTL_VERSION="${PROJECT_VERSION}")
if(NOT TARGET iad_sim)
  message(FATAL_ERROR "the io part needs the sim part (IAD_PARTS): configs describe the simulated device")
endif()
target_link_libraries(iad_io PUBLIC iad::core iad::sim yaml-cpp PRIVATE $<BUILD_INTERFACE:iad_options>)
if(TARGET iad_ident)
  target_link_libraries(iad_io PUBLIC iad::ident)
  target_sources(iad_io PRIVATE identify_log.cpp)
endif()
