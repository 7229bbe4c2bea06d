# situated_msgs: the project's message types (generated from idl/ by idlc, compiled here once),
# the topic registry, sequence/string borrowing helpers and JSON conversion.
#
# Link situated_msgs rather than situated_idl: situated_idl is an INTERFACE library whose
# generated C sources are compiled into every target linking it; situated_msgs compiles them
# once and exports only the include directory of the generated headers.

# Embed the IDL text (one self-contained schema for recorders; see idl.hpp); re-configure
# when it changes.
set(_situated_idl_files ${SITUATED_SOURCE_DIR}/idl/ros2_msgs.idl ${SITUATED_SOURCE_DIR}/idl/situated_msgs.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_situated_idl_files})
set(SITUATED_IDL_TEXT "")
foreach(_f ${_situated_idl_files})
  file(READ ${_f} _text)
  string(REGEX REPLACE "#include[^\n]*\n" "" _text "${_text}")
  string(APPEND SITUATED_IDL_TEXT "${_text}")
endforeach()
if(SITUATED_IDL_TEXT MATCHES "\\)situated_idl\"")
  message(FATAL_ERROR "idl/*.idl contain the raw-string delimiter )situated_idl\"")
endif()
configure_file(src/idl_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp @ONLY)

add_library(situated_msgs STATIC
  src/topics.cpp
  src/json.cpp
  src/schema.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp)
get_target_property(_situated_idl_include_dirs situated_idl INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(situated_msgs PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include
  ${_situated_idl_include_dirs})
target_link_libraries(situated_msgs
  PUBLIC situated_dds nlohmann_json::nlohmann_json
  PRIVATE situated_idl situated_warnings)
