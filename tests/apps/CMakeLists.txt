# CLI tests: they run the real iadctl binary. One file per command.
file(GLOB IAD_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_cli_test.cpp)
iad_add_test(cli_tests SOURCES ${IAD_CLI_TESTS} LIBS iad::io)
add_dependencies(cli_tests iadctl)
