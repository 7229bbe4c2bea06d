situated_add_test(workspace_test
  SOURCES
    map_server_test.cpp
    polygon_workspace_test.cpp
    real_maps_test.cpp
  LIBS situated_workspace situated_proto PNG::PNG ZLIB::ZLIB)
