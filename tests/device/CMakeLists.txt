iad_add_test(device_tests SOURCES netft_rdt_test.cpp netft_screen_test.cpp cia402_test.cpp
             LIBS iad::device)
# through the emulator process (the iadctl binary)
if(TARGET iadctl)
  # the whole loop through three real-time processes keeps its 2 ms periods only in an
  # optimised build: under the sanitizers (3 to 10 times slower) it overruns, so that test is
  # left to the normal build
  set(link_sources netft_link_test.cpp cia402_link_test.cpp hardware_device_test.cpp
                   rdt_faults_test.cpp)
  if(NOT IAD_SANITIZE)
    list(APPEND link_sources hardware_run_test.cpp rdt_faults_run_test.cpp)
  endif()
  iad_add_test(device_link_tests SOURCES ${link_sources} LIBS iad::device iad::io SERIAL)
  add_dependencies(device_link_tests iadctl)
endif()
