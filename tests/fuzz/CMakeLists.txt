# Fuzz targets for every parser of outside input (tests/fuzz/README.md). Each target is built
# with the standalone driver and run by CTest over its seed corpus and regressions (label
# `fuzz`); the fuzz preset (clang, SITUATED_FUZZ=ON) links the same sources with libFuzzer.
add_library(situated_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(situated_fuzz_input PUBLIC situated_store PRIVATE situated_warnings)
if(NOT SITUATED_FUZZ)
  add_library(situated_fuzz_driver STATIC driver.cpp)
  target_link_libraries(situated_fuzz_driver PRIVATE situated_warnings)
endif()
add_custom_target(fuzz)

# situated_add_fuzz(NAME LIBS...): tests/fuzz/NAME_fuzz.cpp as fuzz_NAME, its corpus in
# tests/fuzz/corpus/NAME and the inputs that once failed in tests/fuzz/regressions/NAME.
function(situated_add_fuzz name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fuzz_${name} PRIVATE situated_fuzz_input ${ARGN} situated_warnings)
  add_dependencies(fuzz fuzz_${name})
  if(SITUATED_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_link_libraries(fuzz_${name} PRIVATE situated_fuzz_driver)
    add_test(NAME fuzz.${name} COMMAND fuzz_${name}
             ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
endfunction()

situated_add_fuzz(map_yaml situated_workspace)
situated_add_fuzz(map_image situated_workspace)
situated_add_fuzz(workspace situated_workspace)
situated_add_fuzz(codebook kohonen_encoder_io)
situated_add_fuzz(checkpoint model_trainer_ckpt)
situated_add_fuzz(record_file situated_store)
situated_add_fuzz(dataset model_trainer_io)
situated_add_fuzz(mcap situated_mcap)
situated_add_fuzz(graph_json situated_graph)
situated_add_fuzz(view_session situated_view_core)
situated_add_fuzz(config situated_service)
