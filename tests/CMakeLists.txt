find_package(GTest REQUIRED)
include(GoogleTest)

# garrt_add_test(<module> <sources...>): one GoogleTest executable per module, linked to
# garrt::<module> (tests/<module>/ mirrors src/<module>/), every TEST listed in ctest as
# "<module>.<Suite>.<Name>" and labelled "unit".
function(garrt_add_test module)
  set(target test_${module})
  add_executable(${target} ${ARGN})
  if(TARGET garrt::${module})
    target_link_libraries(${target} PRIVATE garrt::${module})
  endif()
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gmock GTest::gtest_main garrt_build_flags)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${target} PRIVATE
    GARRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GARRT_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    GARRT_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    GARRT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${target} TEST_PREFIX "${module}." PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

# Fuzz targets: GARRT_LIBFUZZER (top-level CMakeLists.txt) makes them libFuzzer programs.

add_subdirectory(stats)
add_subdirectory(geometry)
add_subdirectory(density)
add_subdirectory(io)
add_subdirectory(dpmm)
add_subdirectory(motion)
add_subdirectory(cohort)
if(GARRT_BUILD_ROBOT)
  add_subdirectory(shape)
  add_subdirectory(robot)
  add_subdirectory(grasp)
  add_subdirectory(scene)
endif()
add_subdirectory(fuzz)
if(GARRT_BUILD_PLANNING)
  add_subdirectory(planning)
endif()
if(GARRT_BUILD_TOOLS)
  add_subdirectory(tools)
  if(GARRT_PYTHON_BUILT)
    add_subdirectory(python)
  endif()
endif()
if(GARRT_BUILD_VIEW AND GARRT_BUILD_TOOLS)
  add_subdirectory(view)
endif()

# The module graph of docs/design.md against every #include of the modules.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_FOUND)
  add_test(NAME design.module_graph COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/design/test_module_graph.py)
  set_tests_properties(design.module_graph PROPERTIES LABELS unit)
endif()
