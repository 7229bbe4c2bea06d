situated_add_service(branch_detector KERNEL src/detector.cpp src/gate.cpp src/pairing.cpp NODE src/node.cpp KERNEL_LIBS sensor_driver_kernel)
