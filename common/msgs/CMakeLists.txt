# situated_msgs: the project's message types (generated from idl/ by idlc, compiled here once),
# the topic registry, sequence/string borrowing helpers and JSON conversion.
#
# Link situated_msgs rather than situated_idl: situated_idl is an INTERFACE library whose
# generated C sources are compiled into every target linking it; situated_msgs compiles them
# once and exports only the include directory of the generated headers.

add_library(situated_msgs STATIC
  src/topics.cpp
  src/json.cpp)
get_target_property(_situated_idl_include_dirs situated_idl INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(situated_msgs PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${_situated_idl_include_dirs})
target_link_libraries(situated_msgs
  PUBLIC situated_dds nlohmann_json::nlohmann_json
  PRIVATE situated_idl situated_warnings)
