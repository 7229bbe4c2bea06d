# situated_plan: the planner kernel of the paper (sections 4.2-4.3, 5.2-5.3): the cost of eq. (4)
# through the forward model's cascade, steepest descent with momentum (eq. 6), the chaotic
# steepest descent (eqs. 7-8), binary-program baselines and the d2 study. Eigen and the standard
# library only.
add_library(situated_plan STATIC
  src/baselines.cpp
  src/config.cpp
  src/cost.cpp
  src/d2_study.cpp
  src/search.cpp)
target_include_directories(situated_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(situated_plan PUBLIC situated_rnn Eigen3::Eigen situated_core PRIVATE situated_warnings)
# Unoptimised Eigen code is ~2,000x slower than Release here (one CSD iteration: ~2 us in Release,
# ~4 ms at -O0 under ASan+UBSan), which makes the planner's tests take minutes in Debug and
# sanitizer builds; -O1 keeps every sanitizer check and brings it to ~tens of us.
target_compile_options(situated_plan PRIVATE $<$<CONFIG:Debug>:-O1>)
