# situated_workspace: loading workspaces into geometry::World: ROS map_server maps (YAML + PGM/PNG,
# converted exactly as nav2's map_io does) and polygon workspaces (situated.proto.Workspace in
# protobuf text format), name resolution, and the nav_msgs/OccupancyGrid-style JSON export.
add_library(situated_workspace STATIC
  src/map_server.cpp
  src/workspace.cpp)
target_include_directories(situated_workspace PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_workspace
  PUBLIC situated_geometry situated_proto nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp PNG::PNG situated_warnings)
# The shipped workspaces, for default_search_dirs().
target_compile_definitions(situated_workspace PRIVATE
  SITUATED_WORKSPACE_SOURCE_DIR="${SITUATED_SOURCE_DIR}/deploy/workspaces")
