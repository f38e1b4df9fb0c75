# Fuzz harnesses (LLVMFuzzerTestOneInput), one per reader. Always built as replay programs
# (fuzz_NAME_replay) that ctest runs over the committed corpus in corpus/NAME; with RVX_FUZZ
# (clang, libFuzzer) also as libFuzzer programs fuzz_NAME. docs/robustness.md has the commands.
set(RVX_FUZZ_HARNESSES mesh nifti metaimage dicom_file dicom_series transfer_function label_table rt_plan rt_struct scene_file)
foreach(h IN LISTS RVX_FUZZ_HARNESSES)
  add_executable(fuzz_${h}_replay fuzz_${h}.cpp replay_main.cpp)
  target_link_libraries(fuzz_${h}_replay PRIVATE rvx_io)
  target_include_directories(fuzz_${h}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME fuzz_replay_${h} COMMAND fuzz_${h}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
  set_tests_properties(fuzz_replay_${h} PROPERTIES LABELS "fuzz;sanitize" TIMEOUT 300)
  list(APPEND replays fuzz_${h}_replay)
  if(RVX_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.cpp)
    target_link_libraries(fuzz_${h} PRIVATE rvx_io)
    target_include_directories(fuzz_${h} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
set(RVX_FUZZ_REPLAYS ${replays} PARENT_SCOPE)
# The sanitizer stage of .ci/run builds these in the clang ASan+UBSan tree (RVX_FUZZ).
add_custom_target(fuzz_replays DEPENDS ${replays})
