# The scoring of the learning experiment (no DDS), tested on its own.
add_library(situated_learn_eval STATIC learn_eval.cpp)
target_include_directories(situated_learn_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(situated_learn_eval PRIVATE situated_warnings)

# The measurements of the attractor experiment (no DDS), tested on their own.
add_library(situated_attractor_eval STATIC attractor_eval.cpp)
target_include_directories(situated_attractor_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(situated_attractor_eval PUBLIC Eigen3::Eigen PRIVATE situated_warnings)

# The offline replay of the learning test on recorded sequences (no DDS), tested on its own.
add_library(situated_retrain_eval STATIC retrain_eval.cpp)
target_include_directories(situated_retrain_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(situated_retrain_eval PUBLIC situator_kernel PRIVATE situated_learn_eval situated_warnings)

# `situated goal --point`: a point of the workspace as a node of the true graph and its image (no DDS).
add_library(situated_goal_point STATIC goal_point.cpp)
target_include_directories(situated_goal_point PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(situated_goal_point PUBLIC situated_graph PRIVATE nlohmann_json::nlohmann_json situated_warnings)

# The `situated` command-line tool: one executable, one subcommand per file.
add_executable(situated
  main.cpp
  echo.cpp
  map_commands.cpp
  experiment_wander.cpp
  experiment_common.cpp
  experiment_learn.cpp
  status.cpp
  health_board.cpp
  up.cpp
  scenario.cpp
  goal.cpp
  record.cpp
  replay.cpp
  experiment_plan.cpp
  held_robot.cpp
  security_init.cpp
  experiment_recovery.cpp
  experiment_csd.cpp
  experiment_attractor.cpp
  experiment_retrain.cpp
  bench_pipeline.cpp
  bench_train.cpp
  report.cpp
  plots.cpp
  view.cpp)
target_compile_definitions(situated PRIVATE SITUATED_SOURCE_DIR="${SITUATED_SOURCE_DIR}")
# A few sources per translation unit: what CLI11 and nlohmann/json instantiate is compiled once
# per batch instead of once per source.
set_target_properties(situated PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)
set_source_files_properties(experiment_attractor.cpp experiment_retrain.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(situated PRIVATE situated_msgs situated_dds situated_launch situated_workspace
  world_simulator_core sensor_driver_core branch_detector_core situated_graph
  situated_learn_eval situated_attractor_eval situated_retrain_eval situated_goal_point situated_mapgen_wander PNG::PNG model_trainer_core situator_core model_trainer_ckpt kohonen_encoder_kernel kohonen_encoder_io situated_plan
  situated_mcap situated_view_core situated_view_ws situated_view_page nlohmann_json::nlohmann_json CLI11::CLI11 situated_warnings)
