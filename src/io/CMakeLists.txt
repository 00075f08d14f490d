add_library(iad_io
  config.cpp
  csv_log.cpp
  files.cpp
  json.cpp
  replay.cpp
)
add_library(iad::io ALIAS iad_io)
if(NOT TARGET iad_sim)
  message(FATAL_ERROR "the io part needs the sim part (IAD_PARTS): configs describe the simulated device")
endif()
target_link_libraries(iad_io PUBLIC iad::core iad::sim yaml-cpp PRIVATE iad_options)
if(TARGET iad_ident)
  target_link_libraries(iad_io PUBLIC iad::ident)
endif()
