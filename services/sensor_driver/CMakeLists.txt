situated_add_service(sensor_driver KERNEL src/range_profile.cpp NODE src/node.cpp)
