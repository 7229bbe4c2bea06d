# situated_bench_train: situated_rnn's training against libtorch (main.cpp has the details).
#
# libtorch (Debian's libtorch-dev, `deploy/install-deps.sh --bench`) is optional: without it the
# benchmark is built without its libtorch peer, reports libtorch as unavailable and exits
# non-zero only with --require-libtorch. libtorch is linked into this benchmark only: its one
# translation unit (torch_peer.cpp) is a library of its own. The torch headers come in as system
# includes (the imported target's, and /usr/include on Debian), so the project's warning flags
# (-Werror in CI) apply to our code in it only; Debian's 1.13 headers give no warning there.
option(SITUATED_BENCH_LIBTORCH "Compare the training benchmark against libtorch when it is found" ON)

if(SITUATED_BENCH_LIBTORCH)
  # Debian: /usr/lib/<arch>/cmake/Torch/TorchConfig.cmake, found through the default prefix.
  find_package(Torch QUIET CONFIG)
endif()

add_executable(situated_bench_train main.cpp)
target_link_libraries(situated_bench_train PRIVATE situated_rnn situated_core CLI11::CLI11
  nlohmann_json::nlohmann_json situated_warnings)

if(SITUATED_BENCH_LIBTORCH AND Torch_FOUND AND TARGET torch)
  message(STATUS "situated_bench_train: comparing against libtorch (${Torch_DIR})")
  add_library(situated_bench_train_torch STATIC torch_peer.cpp)
  target_link_libraries(situated_bench_train_torch PRIVATE torch situated_warnings)
  target_link_libraries(situated_bench_train PRIVATE situated_bench_train_torch)
  set(SITUATED_BENCH_TRAIN_TORCH ON)
else()
  if(SITUATED_BENCH_LIBTORCH)
    message(STATUS "situated_bench_train: libtorch not found, building without the libtorch peer")
  else()
    message(STATUS "situated_bench_train: SITUATED_BENCH_LIBTORCH=OFF, building without the libtorch peer")
  endif()
  target_sources(situated_bench_train PRIVATE torch_peer_none.cpp)
  set(SITUATED_BENCH_TRAIN_TORCH OFF)
endif()

# Smoke test (1-2 s; ~5 s under ASan): the benchmark runs as users start it (`situated bench
# train`, every option passed through), writes every field, and the gradients and descents of
# both agree (libtorch required when it was found).
if(SITUATED_BUILD_TESTS)
  set(_json ${CMAKE_CURRENT_BINARY_DIR}/bench_train_smoke.json)
  set(_args bench train --iterations 200 --torch-iterations 200 --json ${_json})
  if(SITUATED_BENCH_TRAIN_TORCH)
    list(APPEND _args --require-libtorch)
  endif()
  add_test(NAME BenchTrainSmoke
    COMMAND ${CMAKE_COMMAND} -DBENCH=$<TARGET_FILE:situated> "-DARGS=${_args}"
      -DJSON=${_json} -DTORCH=${SITUATED_BENCH_TRAIN_TORCH} -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke_test.cmake)
  set_tests_properties(BenchTrainSmoke PROPERTIES TIMEOUT 120 LABELS bench)
endif()
