situated_add_test(rnn_test
  SOURCES
    model_test.cpp
    gradient_test.cpp
    train_test.cpp
  LIBS situated_rnn)

# The kernel alone, compiled with Eigen's runtime allocation check: its iteration loop must not
# allocate. Links nothing else built with Eigen (the check changes Eigen's inline functions).
situated_add_test(rnn_no_alloc_test SOURCES no_alloc_test.cpp LIBS Eigen3::Eigen situated_core)
target_include_directories(rnn_no_alloc_test PRIVATE ${SITUATED_SOURCE_DIR}/common/rnn/include)

# Speed and quality on the synthetic environment (a tool, not a test).
add_executable(rnn_train_tool rnn_train_tool.cpp)
target_link_libraries(rnn_train_tool PRIVATE situated_rnn situated_warnings)

# The AVX2 translation unit of situated_rnn shares no symbol with the generic code.
add_test(NAME RnnIsaSymbols
  COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<TARGET_OBJECTS:situated_rnn>"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/isa_symbols_test.cmake)
