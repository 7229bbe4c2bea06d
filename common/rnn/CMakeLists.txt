# situated_rnn: the forward model of the paper (Fig. 5, eq. 2), its lookahead and open-loop
# rollouts, and its training by BPTT (eq. 3). Eigen and the standard library only.
add_library(situated_rnn STATIC
  src/dataset.cpp
  src/evaluate.cpp
  src/model.cpp
  src/train.cpp)
target_include_directories(situated_rnn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_rnn PUBLIC Eigen3::Eigen situated_core PRIVATE situated_warnings)

# On x86-64 the float training is also compiled for AVX2 and FMA, in its own translation unit
# (the only one given these flags), and chosen at run time where the CPU has both. No
# contraction of a * b + c into an FMA by the compiler: Eigen runs the first elements of an
# unaligned array in scalar code and the rest in packets, which would then round differently
# and make a training depend on the addresses (the kernel's own FMAs are explicit). Debug builds
# optimise this file too: unoptimised, `flatten` inlines nothing and the file would define Eigen's
# inline functions for AVX2 that generic callers could then be linked to (RnnIsaSymbols).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_sources(situated_rnn PRIVATE src/train_avx2.cpp)
  set_source_files_properties(src/train_avx2.cpp PROPERTIES COMPILE_OPTIONS "$<$<CONFIG:Debug>:-O2>;-mavx2;-mfma;-ffp-contract=off"
    SKIP_UNITY_BUILD_INCLUSION ON)
  target_compile_definitions(situated_rnn PRIVATE SITUATED_RNN_AVX2_FMA=1)
endif()
