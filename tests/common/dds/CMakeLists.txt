# Tests of situated_dds, situated_msgs and `situated echo`. DDS domains 10-19 (and 64, below):
#   10 situated_dds_test   11 situated_msgs_test   19 situated_echo_test
# Every test also uses topic names or namespaces unique to its process, so parallel runs
# (ctest -j, several build trees) don't see each other's samples.
situated_add_test(situated_dds_test
  SOURCES dds_test.cpp
  LIBS situated_dds situated_msgs)
situated_add_test(situated_msgs_test
  SOURCES msgs_test.cpp
  LIBS situated_msgs)
situated_add_test(situated_echo_test
  SOURCES echo_test.cpp
  LIBS situated_msgs)
add_dependencies(situated_echo_test situated)  # runs bin/situated
# Domain 64 (of the record/replay range 60-64): SerializedReader/SerializedWriter.
situated_add_test(situated_serialized_test
  SOURCES serialized_test.cpp
  LIBS situated_msgs)
