add_subdirectory(geometry)
add_subdirectory(workspace)
add_subdirectory(dds)
add_subdirectory(msgs)
