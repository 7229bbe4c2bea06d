situated_add_service(chaotic_planner
  KERNEL src/planner.cpp
  NODE src/node.cpp
  KERNEL_LIBS situated_plan)
