# The map generator (tools/mapgen).
situated_add_test(mapgen_test
  SOURCES config_test.cpp free_space_test.cpp map_files_test.cpp mapgen_test.cpp
  LIBS situated_mapgen situated_workspace)

# `situated map generate` and `situated map wander-check` (runs the built binary).
situated_add_test(mapgen_cli_test SOURCES mapgen_cli_test.cpp LIBS situated_mapgen situated_workspace)
add_dependencies(mapgen_cli_test situated)

# The wander check: the body chain in-process on a few generated maps (label `wander`).
if(TARGET situated_mapgen_wander)
  situated_test_executable(mapgen_wander_test wander/wander_check_test.cpp situated_mapgen_wander)
  gtest_discover_tests(mapgen_wander_test DISCOVERY_TIMEOUT 30 PROPERTIES LABELS wander TIMEOUT 300)
endif()
