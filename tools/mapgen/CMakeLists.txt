# situated_mapgen: seeded random workspaces (occupancy grids written as map_server YAML + PGM)
# for tests and for users' own test worlds. Geometry and the standard library only.
add_library(situated_mapgen STATIC
  src/config.cpp
  src/free_space.cpp
  src/layout.cpp
  src/map_files.cpp
  src/mapgen.cpp)
target_include_directories(situated_mapgen PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_mapgen PUBLIC situated_geometry situated_core PRIVATE situated_warnings)
