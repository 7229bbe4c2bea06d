situated_add_test(geometry_test
  SOURCES
    raycast_test.cpp
    clearance_test.cpp
    obstacles_test.cpp
    rasterize_test.cpp
    free_pose_test.cpp
  LIBS situated_geometry)
