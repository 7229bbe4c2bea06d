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

# situated_mapgen_wander: the wander check, generated maps wandered by the body chain in-process
# (situated_graph's graph::Chain).
if(TARGET situated_graph)
  add_library(situated_mapgen_wander STATIC wander/src/wander_check.cpp)
  target_include_directories(situated_mapgen_wander PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/wander/include)
  target_link_libraries(situated_mapgen_wander PUBLIC situated_mapgen situated_graph PRIVATE situated_warnings)
endif()
