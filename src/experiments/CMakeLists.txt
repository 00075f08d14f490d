add_library(iad_experiments
  registry.cpp
  reproduce.cpp
  shaping.cpp
  shaping_experiments.cpp
  sim_support.cpp
  table1.cpp
  fig2.cpp
  fig3.cpp
  fig7_8.cpp
  mismatch.cpp
  fig9.cpp
  fig10.cpp
  fig12.cpp
  tasks.cpp
  variable_admittance.cpp
  payload.cpp
  safety.cpp
)
add_library(iad::experiments ALIAS iad_experiments)
target_link_libraries(iad_experiments PUBLIC iad::core iad::io PRIVATE $<BUILD_INTERFACE:iad_options>)
foreach(part ident sim)
  if(TARGET iad_${part})
    target_link_libraries(iad_experiments PUBLIC iad::${part})
  endif()
endforeach()
