# the fixtures the tests and the benchmarks share (fixtures.hpp): the paper's controller, the
# ideal device around a controller, a file reader
add_library(iad_test_fixtures STATIC fixtures.cpp)
target_include_directories(iad_test_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(iad_test_fixtures PUBLIC iad::core PRIVATE iad_options)
