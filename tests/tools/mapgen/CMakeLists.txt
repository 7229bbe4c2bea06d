# The map generator (tools/mapgen).
situated_add_test(mapgen_test
  SOURCES config_test.cpp free_space_test.cpp map_files_test.cpp mapgen_test.cpp
  LIBS situated_mapgen situated_workspace)
