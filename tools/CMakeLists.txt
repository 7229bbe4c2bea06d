if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/graph/CMakeLists.txt)
  add_subdirectory(graph)
endif()
add_subdirectory(situated)
