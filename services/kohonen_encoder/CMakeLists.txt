situated_add_service(kohonen_encoder KERNEL src/encoding.cpp NODE src/node.cpp KERNEL_LIBS situated_som
  NODE_LIBS kohonen_encoder_io situated_proto situated_store)
# Codebook files: protobuf at the edge, apart from the kernel.
add_library(kohonen_encoder_io STATIC src/codebook_io.cpp)
target_include_directories(kohonen_encoder_io PUBLIC include)
target_link_libraries(kohonen_encoder_io PUBLIC situated_som PRIVATE situated_proto situated_store situated_warnings)
