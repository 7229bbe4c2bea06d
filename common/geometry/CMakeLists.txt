# situated_geometry: the math kernel of the simulated world (occupancy grids, polygon worlds,
# temporary obstacles, ray casting, clearance, rasterisation, free start poses). Eigen only:
# no protobuf, DDS or logging here.
add_library(situated_geometry STATIC
  src/distance_transform.cpp
  src/free_pose.cpp
  src/grid_world.cpp
  src/obstacles.cpp
  src/occupancy_grid.cpp
  src/polygon.cpp
  src/polygon_world.cpp
  src/rasterize.cpp
  src/world.cpp)
target_include_directories(situated_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_geometry PUBLIC Eigen3::Eigen PRIVATE situated_warnings)
