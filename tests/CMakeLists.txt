include(GoogleTest)

# allocation counting, linked into every test executable
add_library(iad_test_support OBJECT support/no_alloc.cpp)
target_include_directories(iad_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(iad_test_support PRIVATE iad_options)

# iad_add_test(NAME SOURCES a.cpp b.cpp LIBS iad::core [PREFIX p.] [DEFINES D] [SERIAL])
# SERIAL: its tests run alone (real-time processes talking over sockets)
function(iad_add_test name)
  cmake_parse_arguments(T "SERIAL" "PREFIX" "SOURCES;LIBS;DEFINES" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:iad_test_support>)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(${name} PRIVATE ${T_LIBS} iad_test_fixtures GTest::gtest
                                        GTest::gtest_main GTest::gmock iad_options)
  target_compile_definitions(${name} PRIVATE IAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             IAD_BINARY_DIR="${PROJECT_BINARY_DIR}" ${T_DEFINES})
  set(serial FALSE)
  if(T_SERIAL)
    set(serial TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 TEST_PREFIX "${T_PREFIX}"
                       PROPERTIES TIMEOUT 600 RUN_SERIAL ${serial})
endfunction()

foreach(part ${IAD_PARTS} apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# the sections of docs/ that the sources, the config and the docs cite
add_subdirectory(docs)

# the installed package: examples/ built against a temporary prefix with find_package, and run;
# pkg-config; the installed tool and Python module (scripts/check-install). Not in the sanitizer
# builds: the examples are built without the sanitizers.
if(NOT IAD_SANITIZE AND TARGET iadctl AND TARGET iad_experiments)
  add_test(NAME Install.ExamplesBuildAndRunAgainstTheInstalledPrefix
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-install ${PROJECT_BINARY_DIR}
                   ${PROJECT_BINARY_DIR}/install-check)
  set_tests_properties(Install.ExamplesBuildAndRunAgainstTheInstalledPrefix PROPERTIES TIMEOUT 900)
endif()

# the linear model of the device and a person's arm, scripts/coupled-stability (pytest)
if(Python3_EXECUTABLE)
  add_test(NAME Scripts.CoupledStabilityModel
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/scripts
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  if(TARGET iadctl)
    set_tests_properties(Scripts.CoupledStabilityModel PROPERTIES
      ENVIRONMENT "IADCTL=$<TARGET_FILE:iadctl>")
  endif()
endif()

# the Python module against the CLI (pytest, Debian's python3-pytest)
if(TARGET iadctl_python AND TARGET iadctl)
  add_test(NAME Python.ModuleEqualsTheCliAndItsSweep
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
  set_tests_properties(Python.ModuleEqualsTheCliAndItsSweep PROPERTIES
    TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;IADCTL=$<TARGET_FILE:iadctl>")
endif()
