# The Python package `garrt`: the extension garrt._garrt (pybind11, src/) under the pure-Python
# modules of garrt/. Built into <build>/python/garrt, so `PYTHONPATH=<build>/python` imports it
# from the build tree; installed into <prefix>/${GARRT_PYTHON_INSTALL_DIR}/garrt.
if(GARRT_SANITIZE)
  message(STATUS "garrt Python module: skipped under GARRT_SANITIZE (the sanitizer runtime cannot load into Python)")
  return()
endif()
if(NOT GARRT_BUILD_PLANNING)
  message(STATUS "garrt Python module: skipped, it needs GARRT_BUILD_PLANNING")
  return()
endif()

# The interpreter: the one given (-DPython3_EXECUTABLE=...), else the first python3 that imports
# numpy (a python3 first on PATH without numpy, such as a bare pyenv build, would build a module
# that cannot be used), else the first python3.
if(NOT Python3_EXECUTABLE)
  find_program(GARRT_PATH_PYTHON3 python3)
  foreach(candidate IN ITEMS ${GARRT_PATH_PYTHON3} /usr/bin/python3)
    if(EXISTS "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "Python interpreter of the garrt module")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "garrt Python module: skipped (pybind11 or the Python headers not found; "
                 "Debian: pybind11-dev python3-dev)")
  return()
endif()
message(STATUS "garrt Python module: for ${Python3_EXECUTABLE} (Python ${Python3_VERSION})")
set(GARRT_PYTHON_INSTALL_DIR
    "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where `cmake --install` puts the garrt package, relative to the prefix")
set(GARRT_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" PARENT_SCOPE)
set(GARRT_PYTHON_BUILT ON PARENT_SCOPE)

set(package_dir ${CMAKE_BINARY_DIR}/python/garrt)
pybind11_add_module(garrt_python MODULE NO_EXTRAS src/module.cpp src/common.cpp src/density.cpp src/fit.cpp
                    src/planning.cpp src/motion.cpp)
# NO_EXTRAS: no link-time optimisation (minutes of serial LTO on 2 cores for nothing measurable:
# the time is spent inside the static libraries, compiled with -O3 as always).
set_target_properties(garrt_python PROPERTIES OUTPUT_NAME _garrt LIBRARY_OUTPUT_DIRECTORY ${package_dir}
                                              CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(garrt_python PRIVATE garrt::dpmm garrt::density garrt::motion garrt::planning
                                           garrt_build_flags)

# The pure-Python modules, copied next to the extension whenever they change.
file(GLOB py_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/garrt/*.py)
set(py_outputs)
foreach(src IN LISTS py_sources)
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src}
                     ${package_dir}/${name} DEPENDS ${src} VERBATIM)
  list(APPEND py_outputs ${package_dir}/${name})
endforeach()
add_custom_target(garrt_python_files ALL DEPENDS ${py_outputs})
# garrt.__version__: the project's version (the top-level project(VERSION ...)).
file(CONFIGURE OUTPUT ${package_dir}/_version.py
     CONTENT "__version__ = \"${PROJECT_VERSION}\"  # the project's version (CMakeLists.txt), written by CMake\n")
add_dependencies(garrt_python garrt_python_files)

install(TARGETS garrt_python LIBRARY DESTINATION ${GARRT_PYTHON_INSTALL_DIR}/garrt)
install(FILES ${py_sources} ${package_dir}/_version.py DESTINATION ${GARRT_PYTHON_INSTALL_DIR}/garrt)
