include(GoogleTest)

# situated_test_executable(NAME SOURCES LIBS): a GoogleTest executable with the source and bin
# directories compiled in; the two functions below register it.
function(situated_test_executable name sources libs)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${libs} GTest::gtest GTest::gtest_main situated_warnings)
  target_include_directories(${name} PRIVATE ${SITUATED_SOURCE_DIR}/tests/support)
  target_compile_definitions(${name} PRIVATE
    SITUATED_SOURCE_DIR="${SITUATED_SOURCE_DIR}"
    SITUATED_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
endfunction()

# situated_add_test(NAME SOURCES ... LIBS ...): one GoogleTest executable registered with CTest.
function(situated_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  situated_test_executable(${name} "${T_SOURCES}" "${T_LIBS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30)
endfunction()

# situated_add_integration_test(NAME SOURCES ... LIBS ... DEPENDS ... TIMEOUT S [E2E]): a GoogleTest
# executable over loopback DDS, labelled `integration`, built after the binaries it starts. E2E
# also labels it `e2e` (whole experiments: the sanitizer half of deploy/run-tests.sh leaves them
# out; `ctest --preset asan -L e2e` runs them under the sanitizers).
function(situated_add_integration_test name)
  cmake_parse_arguments(T "E2E" "TIMEOUT" "SOURCES;LIBS;DEPENDS" ${ARGN})
  situated_test_executable(${name} "${T_SOURCES}" "${T_LIBS}")
  if(T_DEPENDS)
    add_dependencies(${name} ${T_DEPENDS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 TEST_LIST ${name}_TESTS PROPERTIES LABELS integration TIMEOUT ${T_TIMEOUT})
  if(T_E2E)
    # A second label: gtest_discover_tests passes no list through PROPERTIES, so a file read
    # after its own (test include files run in order) labels the discovered tests.
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${name}_e2e.cmake
         "set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"integration;e2e\")\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/${name}_e2e.cmake)
  endif()
endfunction()

add_subdirectory(fuzz)
add_subdirectory(common/geometry)
add_subdirectory(common/workspace)
add_subdirectory(common/dds)
add_subdirectory(common/mcap)
add_subdirectory(common/som)
add_subdirectory(common/rnn)
foreach(dir common/plan tools/graph tools/mapgen)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

situated_add_test(motion_test SOURCES common/core/motion_test.cpp LIBS situated_core)
situated_add_test(restart_test SOURCES common/launch/restart_test.cpp LIBS situated_launch)
situated_add_test(params_test SOURCES common/service/params_test.cpp LIBS situated_service)
# DDS domain 84: service::Subscription over loopback.
situated_add_test(subscription_test SOURCES common/service/subscription_test.cpp LIBS situated_service)
situated_add_test(range_profile_test SOURCES services/sensor_driver/range_profile_test.cpp LIBS sensor_driver_kernel)
situated_add_test(detector_test SOURCES services/branch_detector/detector_test.cpp LIBS branch_detector_kernel)
situated_add_test(gate_test SOURCES services/branch_detector/gate_test.cpp LIBS branch_detector_kernel)
situated_add_test(pairing_test SOURCES services/branch_detector/pairing_test.cpp LIBS branch_detector_kernel)
situated_add_test(sim_test SOURCES services/world_simulator/sim_test.cpp LIBS world_simulator_kernel)

# Integration over loopback DDS: real processes, each test on domains of its own (30-57, 60-69).
situated_add_integration_test(integration_wander_test SOURCES integration/wander_test.cpp TIMEOUT 400
  LIBS situated_dds situated_launch nlohmann_json::nlohmann_json
  DEPENDS situated world_simulator sensor_driver branch_detector)

  add_executable(service_docs_test integration/service_docs_test.cpp)
  target_link_libraries(service_docs_test PRIVATE GTest::gtest GTest::gtest_main situated_warnings)
  target_compile_definitions(service_docs_test PRIVATE SITUATED_SOURCE_DIR="${SITUATED_SOURCE_DIR}"
    SITUATED_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(service_docs_test world_simulator sensor_driver branch_detector kohonen_encoder model_trainer situator chaotic_planner)
  gtest_discover_tests(service_docs_test DISCOVERY_TIMEOUT 30)

# Faults: services killed in the middle of their work (DDS domain 87). E2E: a full training runs
# twice, over two minutes under the sanitizers.
situated_add_integration_test(integration_fault_test SOURCES integration/fault_test.cpp TIMEOUT 400 E2E
  LIBS situated_msgs situated_dds situated_launch model_trainer_io model_trainer_ckpt
  DEPENDS model_trainer)

# A service started on a state directory it cannot use (DDS domain 85).
situated_add_integration_test(integration_bad_state_test SOURCES integration/bad_state_test.cpp TIMEOUT 120
  LIBS situated_launch situated_store situated_msgs model_trainer_io model_trainer_ckpt DEPENDS model_trainer kohonen_encoder)

# DDS Security: `situated security init`, strangers, permissions, the wire (DDS domains 77, 78);
# the whole system secured (79).
situated_add_integration_test(integration_security_test SOURCES integration/security_test.cpp TIMEOUT 240
  LIBS situated_msgs situated_dds situated_launch)
situated_add_integration_test(integration_security_up_test SOURCES integration/security_up_test.cpp TIMEOUT 700 E2E
  LIBS situated_launch nlohmann_json::nlohmann_json)

situated_add_integration_test(integration_robustness_test SOURCES integration/robustness_test.cpp TIMEOUT 120
  LIBS situated_msgs situated_dds situated_launch
  DEPENDS world_simulator sensor_driver branch_detector)

situated_add_test(record_file_test SOURCES common/store/record_file_test.cpp LIBS situated_store)
situated_add_test(situator_test SOURCES services/situator/situator_test.cpp LIBS situator_kernel)
situated_add_test(episodes_test SOURCES services/situator/episodes_test.cpp LIBS situator_kernel)
situated_add_test(encoding_test SOURCES services/kohonen_encoder/encoding_test.cpp LIBS kohonen_encoder_kernel)
  situated_add_test(codebook_io_test SOURCES services/kohonen_encoder/codebook_io_test.cpp
    LIBS kohonen_encoder_io situated_proto situated_store)
situated_add_test(dataset_io_test SOURCES services/model_trainer/dataset_io_test.cpp LIBS model_trainer_io)

situated_add_integration_test(integration_encoder_test SOURCES integration/encoder_test.cpp TIMEOUT 120
  LIBS situated_msgs situated_dds situated_launch
  DEPENDS kohonen_encoder model_trainer situator world_simulator sensor_driver branch_detector)
situated_add_test(planner_policy_test SOURCES services/chaotic_planner/planner_test.cpp LIBS chaotic_planner_kernel)
situated_add_test(learn_eval_test SOURCES tools/situated/learn_eval_test.cpp LIBS situated_learn_eval)
situated_add_test(view_protocol_test SOURCES tools/view/protocol_test.cpp tools/view/cdr_test.cpp LIBS situated_view_core)
situated_add_test(goal_point_test SOURCES tools/situated/goal_point_test.cpp LIBS situated_goal_point nlohmann_json::nlohmann_json)
situated_add_test(attractor_eval_test SOURCES tools/situated/attractor_eval_test.cpp LIBS situated_attractor_eval situated_core)
situated_add_test(training_test SOURCES services/model_trainer/training_test.cpp LIBS model_trainer_kernel model_trainer_ckpt)
situated_add_test(training_queue_test SOURCES services/model_trainer/queue_test.cpp LIBS model_trainer_kernel)

situated_add_integration_test(integration_learn_test SOURCES integration/learn_test.cpp TIMEOUT 400
  LIBS situated_msgs situated_dds situated_launch situated_rnn nlohmann_json::nlohmann_json
  DEPENDS situated kohonen_encoder model_trainer situator world_simulator sensor_driver branch_detector)

situated_add_integration_test(integration_status_test SOURCES integration/status_test.cpp TIMEOUT 120
  LIBS situated_launch
  DEPENDS situated world_simulator sensor_driver)

situated_add_integration_test(integration_plan_test SOURCES integration/plan_test.cpp TIMEOUT 200
  LIBS situated_msgs situated_dds situated_launch situated_rnn
  DEPENDS situated chaotic_planner kohonen_encoder situator world_simulator sensor_driver branch_detector)

situated_add_integration_test(integration_up_test SOURCES integration/up_test.cpp TIMEOUT 600 E2E
  LIBS situated_launch nlohmann_json::nlohmann_json
  DEPENDS situated chaotic_planner kohonen_encoder model_trainer situator world_simulator sensor_driver branch_detector)

situated_add_integration_test(integration_plan_experiment_test SOURCES integration/plan_experiment_test.cpp TIMEOUT 900 E2E
  LIBS situated_launch nlohmann_json::nlohmann_json
  DEPENDS situated chaotic_planner kohonen_encoder model_trainer situator world_simulator sensor_driver branch_detector)

situated_add_integration_test(integration_replay_learn_test SOURCES integration/replay_learn_test.cpp TIMEOUT 400
  LIBS situated_msgs situated_dds situated_launch model_trainer_ckpt
  DEPENDS situated kohonen_encoder model_trainer situator world_simulator sensor_driver branch_detector)

situated_add_integration_test(integration_recovery_test SOURCES integration/recovery_test.cpp TIMEOUT 700 E2E
  LIBS situated_launch nlohmann_json::nlohmann_json
  DEPENDS situated kohonen_encoder model_trainer situator world_simulator sensor_driver branch_detector)

# The Docker deployment: docker-compose.yml validates and every service's config file loads.
add_test(NAME DeployCompose.ConfigsAndCompose
  COMMAND bash ${SITUATED_SOURCE_DIR}/tests/deploy/compose_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${SITUATED_SOURCE_DIR})
set_tests_properties(DeployCompose.ConfigsAndCompose PROPERTIES LABELS deploy TIMEOUT 60)
# Three hosts in network namespaces made by the test (192.0.2.0/24, never routed out), a link cut
# and restored during the scenario (DDS domain 89). Needs root: skipped elsewhere.
add_test(NAME DeployNetns.ThreeHostsSurviveACutLink
  COMMAND bash ${SITUATED_SOURCE_DIR}/tests/deploy/netns_test.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} ${SITUATED_SOURCE_DIR})
set_tests_properties(DeployNetns.ThreeHostsSurviveACutLink PROPERTIES LABELS "deploy;e2e" TIMEOUT 300 SKIP_RETURN_CODE 77)

# `situated experiment attractor` on checkpoints made by the test (no DDS), and once learning (DDS domain 65).
situated_add_integration_test(integration_attractor_test SOURCES integration/attractor_test.cpp TIMEOUT 120
  LIBS model_trainer_ckpt kohonen_encoder_io situated_rnn situated_launch nlohmann_json::nlohmann_json
  DEPENDS situated kohonen_encoder model_trainer situator world_simulator sensor_driver branch_detector)
# `situated record` / `situated replay` over loopback DDS (domains 60-64) and the reference MCAP
# reader (tools/mcap-check, node + @mcap/core installed by deploy/install-deps.sh).
situated_add_integration_test(integration_record_replay_test SOURCES integration/record_replay_test.cpp TIMEOUT 200
  LIBS situated_msgs situated_dds situated_launch situated_mcap nlohmann_json::nlohmann_json
  DEPENDS situated)

# `situated view` over loopback DDS (domains 70-71) with the reference Foxglove WebSocket client
# (tools/view-check, node + @foxglove/ws-protocol installed by deploy/install-deps.sh).
situated_add_integration_test(integration_view_test SOURCES integration/view_test.cpp TIMEOUT 200
  LIBS situated_msgs situated_dds situated_launch nlohmann_json::nlohmann_json
  DEPENDS situated)

# `situated report` on a tiny t-maze run: every experiment once (DDS domain 68), collect, resume.
situated_add_integration_test(integration_report_test SOURCES integration/report_test.cpp TIMEOUT 1500 E2E
  LIBS situated_launch nlohmann_json::nlohmann_json
  DEPENDS situated kohonen_encoder model_trainer situator world_simulator sensor_driver branch_detector chaotic_planner)
situated_add_test(retrain_eval_test SOURCES tools/situated/retrain_eval_test.cpp
  LIBS situated_retrain_eval model_trainer_kernel)
# situated experiment retrain on synthetic recorded sequences (no DDS).
situated_add_integration_test(integration_retrain_test SOURCES integration/retrain_test.cpp TIMEOUT 600
  LIBS situated_launch situated_core nlohmann_json::nlohmann_json DEPENDS situated)
# tools/analysis/oracle_mspe.py on synthetic travels with known answers (Debian's python3 + numpy).
add_test(NAME analysis.OracleMspe COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/analysis/oracle_mspe_test.py)
# tools/analysis/goal_kinds.py on a synthetic sweep (planning success by kind of goal).
add_test(NAME analysis.GoalKinds COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/analysis/goal_kinds_test.py)
# tools/analysis/lookahead_errors.py on a synthetic retrain.json (lookahead error by how often a move was trained).
add_test(NAME analysis.LookaheadErrors COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/analysis/lookahead_errors_test.py)
# tools/analysis/uncertain_pairs.py on synthetic probe events (where a (node, decision) splits).
add_test(NAME analysis.UncertainPairs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/analysis/uncertain_pairs_test.py)
# tools/plots/report_plot.py: Table 1 figures of recipes and of labelled sweeps.
add_test(NAME plots.ReportPlot COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/plots/report_plot_test.py)
