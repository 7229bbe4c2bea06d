# situated_add_service(NAME KERNEL src... NODE src... KERNEL_LIBS ... NODE_LIBS ...):
#   <NAME>_kernel  the pure math (no DDS, protobuf, spdlog),
#   <NAME>_core    the DDS node over the kernel (testable without a main),
#   <NAME>         the thin main (src/main.cpp).
function(situated_add_service name)
  cmake_parse_arguments(S "" "" "KERNEL;NODE;KERNEL_LIBS;NODE_LIBS" ${ARGN})
  add_library(${name}_kernel STATIC ${S_KERNEL})
  target_include_directories(${name}_kernel PUBLIC include)
  target_link_libraries(${name}_kernel PUBLIC situated_core ${S_KERNEL_LIBS} PRIVATE situated_warnings)
  add_library(${name}_core STATIC ${S_NODE})
  target_include_directories(${name}_core PUBLIC include)
  target_link_libraries(${name}_core PUBLIC ${name}_kernel situated_service situated_msgs ${S_NODE_LIBS}
    PRIVATE situated_warnings)
  add_executable(${name} src/main.cpp)
  target_link_libraries(${name} PRIVATE ${name}_core situated_warnings)
endfunction()

add_subdirectory(sensor_driver)
add_subdirectory(branch_detector)
add_subdirectory(world_simulator)
add_subdirectory(kohonen_encoder)
add_subdirectory(model_trainer)
add_subdirectory(situator)
add_subdirectory(chaotic_planner)
