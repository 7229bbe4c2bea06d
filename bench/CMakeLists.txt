# Benchmarks: each prints its result as a ratio against a baseline measured in the same run.
foreach(dir train plan)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
