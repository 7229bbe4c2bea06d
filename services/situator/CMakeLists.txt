situated_add_service(situator KERNEL src/situator.cpp src/episodes.cpp NODE src/node.cpp KERNEL_LIBS situated_rnn)
