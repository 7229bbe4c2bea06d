# Each service: a <name>_core library (pure kernels + the DDS node) and a thin <name> main.
add_subdirectory(sensor_driver)
add_subdirectory(branch_detector)
add_subdirectory(world_simulator)
