add_subdirectory(situated)
