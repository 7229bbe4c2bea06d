situated_add_service(world_simulator KERNEL src/sim.cpp NODE src/node.cpp KERNEL_LIBS situated_geometry
  NODE_LIBS situated_workspace nlohmann_json::nlohmann_json)
