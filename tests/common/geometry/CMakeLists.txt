situated_add_test(test_geometry
  SOURCES
    test_raycast.cpp
    test_clearance.cpp
    test_obstacles.cpp
    test_rasterize.cpp
    test_free_pose.cpp
  LIBS situated_geometry)
