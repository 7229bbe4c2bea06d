# situated_view_core: the Foxglove WebSocket protocol of `situated view` (no socket, no DDS).
add_library(situated_view_core STATIC src/protocol.cpp)
target_include_directories(situated_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_view_core PUBLIC nlohmann_json::nlohmann_json PRIVATE situated_warnings)
