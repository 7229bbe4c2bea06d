find_package(ZLIB REQUIRED)
add_library(situated_store STATIC src/record_file.cpp)
target_include_directories(situated_store PUBLIC include)
target_link_libraries(situated_store PRIVATE ZLIB::ZLIB situated_warnings)
