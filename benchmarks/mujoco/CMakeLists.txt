iad_add_benchmark(mujoco_benchmark SOURCES mujoco_benchmark.cpp LIBS iad::mujoco iad::sim)
