# situated_mcap: a self-contained MCAP writer and reader (no DDS; see README.md here).
find_package(ZLIB REQUIRED)
add_library(situated_mcap STATIC src/writer.cpp src/reader.cpp)
target_include_directories(situated_mcap PUBLIC include)
target_link_libraries(situated_mcap PRIVATE ZLIB::ZLIB situated_warnings)
