add_library(iad_io
  config.cpp
  csv_log.cpp
  json.cpp
  replay.cpp
)
add_library(iad::io ALIAS iad_io)
target_link_libraries(iad_io PUBLIC iad::core yaml-cpp PRIVATE iad_options)
foreach(part ident sim)
  if(TARGET iad_${part})
    target_link_libraries(iad_io PUBLIC iad::${part})
  endif()
endforeach()
