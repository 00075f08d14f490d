iad_add_test(ident_tests
  SOURCES
    excitation_test.cpp
    identify_test.cpp
    least_squares_test.cpp
    recursive_test.cpp
    signal_test.cpp
  LIBS iad::ident)

# identification on logs of the simulated device: AML within 1 % (mass), 5 % (viscous), 3 %
# (Coulomb) of the plant
iad_add_test(ident_simulated_tests
  SOURCES simulated_identify_test.cpp
  LIBS iad::ident iad::io iad::sim)
