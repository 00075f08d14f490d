iad_add_test(ident_tests
  SOURCES
    excitation_test.cpp
    identify_test.cpp
    least_squares_test.cpp
    recursive_test.cpp
    signal_test.cpp
  LIBS iad::ident)
