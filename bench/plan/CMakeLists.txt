# situated_bench_plan: one 2,500-iteration CSD plan and the d2 study on a random 10-12-9 model,
# against plain forward steps of the model in the same run (`situated_bench_plan --json FILE`).
add_executable(situated_bench_plan bench_plan.cpp)
target_link_libraries(situated_bench_plan PRIVATE situated_plan CLI11::CLI11 nlohmann_json::nlohmann_json
  situated_warnings)
