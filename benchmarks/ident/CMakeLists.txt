iad_add_benchmark(ident_benchmark SOURCES ident_benchmark.cpp LIBS iad::ident)
