situated_add_test(test_som
  SOURCES
    test_lattice.cpp
    test_topology.cpp
    test_clusters.cpp
    test_determinism.cpp
    test_address.cpp
    test_validation.cpp
  LIBS situated_som)

# The measurement behind the training defaults (see train.hpp); not a test, built on demand:
#   cmake --build <dir> --target som_measure && <dir>/bin/som_measure [PROFILES.csv]
add_executable(som_measure EXCLUDE_FROM_ALL som_measure.cpp)
target_link_libraries(som_measure PRIVATE situated_som situated_warnings)
