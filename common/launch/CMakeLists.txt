add_library(situated_launch STATIC src/process.cpp src/restart.cpp src/stop_signal.cpp)
target_include_directories(situated_launch PUBLIC include)
target_link_libraries(situated_launch PRIVATE situated_warnings)
