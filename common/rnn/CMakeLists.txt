# situated_rnn: the forward model of the paper (Fig. 5, eq. 2), its lookahead and open-loop
# rollouts, and its training by BPTT (eq. 3). Eigen and the standard library only.
add_library(situated_rnn STATIC
  src/dataset.cpp
  src/evaluate.cpp
  src/model.cpp
  src/train.cpp)
target_include_directories(situated_rnn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_rnn PUBLIC Eigen3::Eigen situated_core PRIVATE situated_warnings)
