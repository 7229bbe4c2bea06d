add_library(situated_service STATIC src/params.cpp src/service.cpp src/health.cpp)
target_include_directories(situated_service PUBLIC include)
target_link_libraries(situated_service PUBLIC situated_dds situated_msgs spdlog::spdlog PRIVATE CLI11::CLI11 yaml-cpp situated_warnings)
