# situated_view_core: the Foxglove WebSocket protocol of `situated view` (no socket, no DDS).
add_library(situated_view_core STATIC src/protocol.cpp src/cdr.cpp)
target_include_directories(situated_view_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_view_core PUBLIC nlohmann_json::nlohmann_json PRIVATE situated_warnings)

# situated_view_ws: the WebSocket + HTTP endpoint (websocketpp, standalone asio). websocketpp
# 0.8 does not compile as C++20, so this one target is C++17 behind a C++17 header.
add_library(situated_view_ws STATIC src/ws_endpoint.cpp)
target_include_directories(situated_view_ws PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(situated_view_ws PROPERTIES CXX_STANDARD 17)
find_package(Threads REQUIRED)
target_link_libraries(situated_view_ws PRIVATE Threads::Threads situated_warnings)

# situated_view_page: tools/view/web/index.html built into the binary (re-generated when it changes).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html SITUATED_VIEW_PAGE)
configure_file(src/page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/page.cpp @ONLY)
add_library(situated_view_page STATIC ${CMAKE_CURRENT_BINARY_DIR}/page.cpp)
target_include_directories(situated_view_page PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_view_page PRIVATE situated_warnings)
