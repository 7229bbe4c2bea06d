situated_add_test(test_workspace
  SOURCES
    test_map_server.cpp
    test_polygon_workspace.cpp
    test_real_maps.cpp
  LIBS situated_workspace situated_proto PNG::PNG)
