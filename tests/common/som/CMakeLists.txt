situated_add_test(som_test
  SOURCES
    lattice_test.cpp
    topology_test.cpp
    clusters_test.cpp
    determinism_test.cpp
    address_test.cpp
    validation_test.cpp
  LIBS situated_som)

# The measurement behind the training defaults (see train.hpp); not a test, built on demand:
#   cmake --build <dir> --target som_measure && <dir>/bin/som_measure [PROFILES.csv]
add_executable(som_measure EXCLUDE_FROM_ALL som_measure.cpp)
target_link_libraries(som_measure PRIVATE situated_som situated_warnings)
