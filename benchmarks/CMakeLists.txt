# iad_add_benchmark(NAME SOURCES a.cpp LIBS iad::core)
function(iad_add_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} iad_test_fixtures benchmark::benchmark
                                        iad_options)
endfunction()

foreach(part ${IAD_PARTS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
