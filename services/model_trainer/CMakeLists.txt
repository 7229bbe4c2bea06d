situated_add_service(model_trainer KERNEL src/training.cpp src/queue.cpp NODE src/node.cpp KERNEL_LIBS situated_rnn
  NODE_LIBS model_trainer_io model_trainer_ckpt nlohmann_json::nlohmann_json)
# Dataset and checkpoint files: protobuf at the edge, apart from the kernel.
add_library(model_trainer_io STATIC src/dataset_io.cpp)
target_include_directories(model_trainer_io PUBLIC include)
target_link_libraries(model_trainer_io PRIVATE situated_proto situated_store situated_warnings)
add_library(model_trainer_ckpt STATIC src/checkpoint_io.cpp)
target_include_directories(model_trainer_ckpt PUBLIC include)
target_link_libraries(model_trainer_ckpt PUBLIC situated_rnn PRIVATE situated_proto situated_store situated_warnings)
