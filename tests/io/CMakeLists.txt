garrt_add_test(io test_atomic_file.cpp test_csv.cpp test_pose_csv.cpp test_utf8.cpp)

# Fuzz target for the pose CSV parser. By default (any compiler) it is a plain executable whose
# main() runs a fixed-seed mutation loop over the seed corpus; with GARRT_LIBFUZZER=ON (clang only)
# it is a libFuzzer target instead, and the ctest entry runs a bounded libFuzzer session.

set(GARRT_IO_FUZZ_SEEDS
  ${CMAKE_CURRENT_SOURCE_DIR}/corpus/basic.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/corpus/reordered_extras.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/corpus/crlf_quality.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/corpus/edge_numbers.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/corpus/quoted_extras.csv
  ${CMAKE_CURRENT_SOURCE_DIR}/corpus/bad_number.csv)

add_executable(fuzz_pose_csv fuzz_pose_csv.cpp)
target_link_libraries(fuzz_pose_csv PRIVATE garrt::core garrt_build_flags)

if(GARRT_LIBFUZZER)
  target_compile_definitions(fuzz_pose_csv PRIVATE GARRT_LIBFUZZER)
  target_compile_options(fuzz_pose_csv PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_pose_csv PRIVATE -fsanitize=fuzzer)
  # libFuzzer adds new inputs to the first corpus directory: give it one in the build tree so the
  # seeds in the source tree are never modified.
  set(GARRT_IO_FUZZ_WORK ${CMAKE_CURRENT_BINARY_DIR}/fuzz_pose_csv_corpus)
  file(MAKE_DIRECTORY ${GARRT_IO_FUZZ_WORK})
  add_test(NAME io.fuzz_pose_csv
           COMMAND fuzz_pose_csv -runs=20000 -seed=1 -max_len=4096 ${GARRT_IO_FUZZ_WORK}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
else()
  add_test(NAME io.fuzz_pose_csv COMMAND fuzz_pose_csv --runs 20000 ${GARRT_IO_FUZZ_SEEDS})
endif()
set_tests_properties(io.fuzz_pose_csv PROPERTIES LABELS unit TIMEOUT 300)
