iad_add_test(io_tests SOURCES csv_log_test.cpp config_test.cpp json_test.cpp replay_test.cpp LIBS iad::io)
