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
# The situator: kernel, DDS node, main.
if(TARGET situated_rnn)
  add_library(situator_kernel STATIC situator/src/situator.cpp)
  target_include_directories(situator_kernel PUBLIC situator/include)
  target_link_libraries(situator_kernel PUBLIC situated_core situated_rnn PRIVATE situated_warnings)
  add_library(situator_core STATIC situator/src/node.cpp)
  target_include_directories(situator_core PUBLIC situator/include)
  target_link_libraries(situator_core PUBLIC situator_kernel situated_service situated_msgs PRIVATE situated_warnings)
  add_executable(situator situator/src/main.cpp)
  target_link_libraries(situator PRIVATE situator_core situated_warnings)
endif()

# The Kohonen encoder's kernel (its DDS node comes with the learning services).
if(TARGET situated_som)
  add_library(kohonen_encoder_kernel STATIC kohonen_encoder/src/encoding.cpp)
  target_include_directories(kohonen_encoder_kernel PUBLIC kohonen_encoder/include)
  target_link_libraries(kohonen_encoder_kernel PUBLIC situated_core situated_som PRIVATE situated_warnings)
  # Codebook files: protobuf at the edge, apart from the kernel.
  add_library(kohonen_encoder_io STATIC kohonen_encoder/src/codebook_io.cpp)
  target_include_directories(kohonen_encoder_io PUBLIC kohonen_encoder/include)
  target_link_libraries(kohonen_encoder_io PUBLIC situated_som PRIVATE situated_proto situated_store situated_warnings)
  add_library(kohonen_encoder_core STATIC kohonen_encoder/src/node.cpp)
  target_include_directories(kohonen_encoder_core PUBLIC kohonen_encoder/include)
  target_link_libraries(kohonen_encoder_core PUBLIC kohonen_encoder_kernel situated_service situated_msgs
    PRIVATE kohonen_encoder_io situated_proto situated_store situated_warnings)
  add_executable(kohonen_encoder kohonen_encoder/src/main.cpp)
  target_link_libraries(kohonen_encoder PRIVATE kohonen_encoder_core situated_warnings)
endif()

# The model trainer's dataset files (its DDS node comes with the learning services).
add_library(model_trainer_io STATIC model_trainer/src/dataset_io.cpp)
target_include_directories(model_trainer_io PUBLIC model_trainer/include)
target_link_libraries(model_trainer_io PRIVATE situated_proto situated_store situated_warnings)
add_library(model_trainer_kernel STATIC model_trainer/src/training.cpp)
target_include_directories(model_trainer_kernel PUBLIC model_trainer/include)
target_link_libraries(model_trainer_kernel PUBLIC situated_rnn PRIVATE situated_warnings)
add_library(model_trainer_ckpt STATIC model_trainer/src/checkpoint_io.cpp)
target_include_directories(model_trainer_ckpt PUBLIC model_trainer/include)
target_link_libraries(model_trainer_ckpt PUBLIC situated_rnn PRIVATE situated_proto situated_store situated_warnings)
add_library(model_trainer_core STATIC model_trainer/src/node.cpp)
target_include_directories(model_trainer_core PUBLIC model_trainer/include)
target_link_libraries(model_trainer_core PUBLIC model_trainer_kernel situated_service situated_msgs
  PRIVATE model_trainer_io model_trainer_ckpt nlohmann_json::nlohmann_json situated_warnings)
add_executable(model_trainer model_trainer/src/main.cpp)
target_link_libraries(model_trainer PRIVATE model_trainer_core situated_warnings)
