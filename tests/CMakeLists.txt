include(GoogleTest)

# situated_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable registered with CTest.
function(situated_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main situated_warnings)
  target_compile_definitions(${name} PRIVATE
    SITUATED_SOURCE_DIR="${SITUATED_SOURCE_DIR}"
    SITUATED_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

add_subdirectory(common/geometry)
add_subdirectory(common/workspace)
add_subdirectory(common/dds)
