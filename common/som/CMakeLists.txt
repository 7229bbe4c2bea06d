# situated_som: the Kohonen map of section 3 of the paper (vector quantisation of the 24-value
# range profiles at branch and terminal points onto an l-dimensional lattice, the winner's
# lattice address as output). Math kernel: Eigen and the standard library only.
add_library(situated_som STATIC
  src/address.cpp
  src/codebook.cpp
  src/lattice.cpp
  src/train.cpp)
target_include_directories(situated_som PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_som PUBLIC Eigen3::Eigen situated_core PRIVATE situated_warnings)
