# The `situated` command-line tool: one executable, one subcommand per file.
add_executable(situated
  main.cpp
  echo.cpp
  map_commands.cpp
  experiment_wander.cpp
  experiment_common.cpp
  experiment_learn.cpp
  learn_eval.cpp
  bench_pipeline.cpp
  plots.cpp)
target_compile_definitions(situated PRIVATE SITUATED_SOURCE_DIR="${SITUATED_SOURCE_DIR}")
target_link_libraries(situated PRIVATE situated_msgs situated_dds situated_launch situated_workspace
  world_simulator_kernel sensor_driver_kernel branch_detector_kernel
  nlohmann_json::nlohmann_json CLI11::CLI11 situated_warnings)
