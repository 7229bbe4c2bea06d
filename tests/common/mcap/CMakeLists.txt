# Unit tests of situated_mcap (no DDS).
situated_add_test(situated_mcap_test
  SOURCES mcap_test.cpp
  LIBS situated_mcap)
