# The scoring of the learning experiment (no DDS), tested on its own.
add_library(situated_learn_eval STATIC learn_eval.cpp)
target_include_directories(situated_learn_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(situated_learn_eval PRIVATE situated_warnings)

# The `situated` command-line tool: one executable, one subcommand per file.
add_executable(situated
  main.cpp
  echo.cpp
  map_commands.cpp
  experiment_wander.cpp
  experiment_common.cpp
  experiment_learn.cpp
  status.cpp
  goal.cpp
  record.cpp
  replay.cpp
  experiment_plan.cpp
  experiment_csd.cpp
  bench_pipeline.cpp
  bench_train.cpp
  plots.cpp)
target_compile_definitions(situated PRIVATE SITUATED_SOURCE_DIR="${SITUATED_SOURCE_DIR}")
target_link_libraries(situated PRIVATE situated_msgs situated_dds situated_launch situated_workspace
  world_simulator_core sensor_driver_core branch_detector_core situated_graph
  situated_learn_eval model_trainer_ckpt situated_plan situated_mcap nlohmann_json::nlohmann_json CLI11::CLI11 situated_warnings)
