# The Python package's tests (pytest, Debian python3-pytest), one ctest entry per file so that
# ctest -j runs them side by side. They need the tools (they compare with garrt-fit, garrt-predict,
# garrt-sample and garrt-plan) and the package in <build>/python. Label "python": not in the
# sanitizer run, whose build has no Python module.
set(env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "GARRT_BIN_DIR=$<TARGET_FILE_DIR:garrt-fit>"
        "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
foreach(name density mixture planning motion example api_edges)
  add_test(NAME python.${name}
           COMMAND ${GARRT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT "${env}" LABELS python TIMEOUT 900)
endforeach()
