# situated_dds: a small RAII layer over the Cyclone DDS 0.10 C API (participant, QoS, topic,
# typed writer/reader, waitset, shutdown on SIGINT/SIGTERM), plus ROS 2 topic naming and the
# embedded loopback configuration (deploy/cyclonedds-loopback.xml).

# Embed deploy/cyclonedds-loopback.xml at build time; re-configure when it changes.
set(_situated_loopback_xml_file ${SITUATED_SOURCE_DIR}/deploy/cyclonedds-loopback.xml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_situated_loopback_xml_file})
file(READ ${_situated_loopback_xml_file} SITUATED_LOOPBACK_XML)
if(SITUATED_LOOPBACK_XML MATCHES "\\)situated_xml\"")
  message(FATAL_ERROR "${_situated_loopback_xml_file} contains the raw-string delimiter )situated_xml\"")
endif()
configure_file(src/loopback_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cpp @ONLY)

add_library(situated_dds STATIC
  src/error.cpp
  src/names.cpp
  src/participant.cpp
  src/qos.cpp
  src/topic.cpp
  src/endpoint.cpp
  src/shutdown.cpp
  src/waitset.cpp
  src/serialized.cpp
  src/security.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/loopback_config.cpp)
target_include_directories(situated_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_dds PUBLIC CycloneDDS::ddsc Threads::Threads PRIVATE situated_warnings)
