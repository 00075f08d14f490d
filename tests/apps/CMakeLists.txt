# CLI tests: they run the real iadctl binary. One file per command: <command>_cli_test.cpp
# (config_cli_test.cpp covers check-config).
if(NOT TARGET iadctl)
  return()  # IAD_BUILD_APPS=OFF
endif()
include(${PROJECT_SOURCE_DIR}/cmake/iadctl_commands.cmake)
set(IADCTL_NEEDS_config io)
set(IADCTL_NEEDS_readme ident sim io experiments rt web)  # every command
file(GLOB IAD_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cli_test.cpp)
set(sources "")
foreach(file ${IAD_CLI_TESTS})
  get_filename_component(name ${file} NAME_WE)
  string(REGEX REPLACE "_cli_test$" "" name ${name})
  iadctl_command_available(${name} ok)
  if(ok)
    list(APPEND sources ${file})
  endif()
endforeach()
iad_add_test(cli_tests SOURCES ${sources} LIBS ${IAD_BUILT_LIBS})
add_dependencies(cli_tests iadctl)
