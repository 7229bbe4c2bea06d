situated_add_test(plan_test
  SOURCES
    cost_test.cpp
    search_test.cpp
    baselines_test.cpp
  LIBS situated_plan)

# The kernel alone, compiled with Eigen's runtime allocation check: the planner's iteration must
# not allocate. Links nothing else built with Eigen (the check changes Eigen's inline functions).
situated_add_test(plan_no_alloc_test SOURCES plan_no_alloc_test.cpp LIBS Eigen3::Eigen situated_core)
target_include_directories(plan_no_alloc_test PRIVATE ${SITUATED_SOURCE_DIR}/common/plan/include)

# Measurements behind the planner's defaults (a tool, not a test).
add_executable(plan_tool plan_tool.cpp)
target_link_libraries(plan_tool PRIVATE situated_plan situated_warnings)
