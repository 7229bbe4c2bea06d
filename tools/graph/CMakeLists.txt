# situated_graph: the ground-truth topological graph of a workspace, by probing the noise-free
# simulator chain in-process (evaluation only; nothing of it reaches the robot).
add_library(situated_graph STATIC
  src/graph.cpp
  src/probe.cpp)
target_include_directories(situated_graph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_graph
  PUBLIC world_simulator_kernel sensor_driver_kernel branch_detector_kernel situated_geometry situated_workspace
         nlohmann_json::nlohmann_json
  PRIVATE situated_warnings)
