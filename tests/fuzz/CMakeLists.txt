# libFuzzer targets for every parser (docs/reliability.md, "Fuzzing"). Without GARRT_LIBFUZZER each
# is a plain executable that replays its corpus (tests/fuzz/corpus/<target>, in the repository) and
# runs a fixed-seed mutation loop: ctest runs that, in every build including ASan + UBSan.
# scripts/fuzz builds them with clang and -DGARRT_LIBFUZZER=ON and fuzzes each for a while.
function(garrt_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN} garrt_build_flags)
  target_compile_definitions(fuzz_${name} PRIVATE GARRT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(GARRT_LIBFUZZER)
    target_compile_definitions(fuzz_${name} PRIVATE GARRT_LIBFUZZER)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.${name} COMMAND fuzz_${name} -runs=0 ${corpus})
  else()
    add_test(NAME fuzz.${name} COMMAND fuzz_${name} --runs 3000 ${corpus})
  endif()
  set_tests_properties(fuzz.${name} PROPERTIES LABELS "unit;fuzz" TIMEOUT 600
                       ENVIRONMENT "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp")
endfunction()

garrt_fuzz_target(density_json garrt::density)
garrt_fuzz_target(recordings_csv garrt::motion)
garrt_fuzz_target(targets_csv garrt::motion)
if(GARRT_BUILD_ROBOT)
  garrt_fuzz_target(urdf garrt::robot)
  garrt_fuzz_target(object_yaml garrt::grasp)
  garrt_fuzz_target(mesh_file garrt::shape)
  garrt_fuzz_target(gripper_yaml garrt::grasp)
  garrt_fuzz_target(scene_yaml garrt::scene)
  garrt_fuzz_target(results_json garrt::scene)
endif()
