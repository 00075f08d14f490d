add_library(iad_experiments
  shaping.cpp
)
add_library(iad::experiments ALIAS iad_experiments)
target_link_libraries(iad_experiments PUBLIC iad::core PRIVATE iad_options)
foreach(part ident sim io)
  if(TARGET iad_${part})
    target_link_libraries(iad_experiments PUBLIC iad::${part})
  endif()
endforeach()
