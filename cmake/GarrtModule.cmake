# garrt_module(<name> [SOURCES <file>...] [HEADERS <file>...] [DEPS <target>...] [PRIVATE_DEPS <target>...])
#
# One module, one folder, one target: the headers under include/garrt/<name>/ (and the umbrella
# include/garrt/<name>.hpp), the sources in the calling src/<name>/ folder, built as the library
# garrt_<name> with the alias and export name garrt::<name>. A module without SOURCES is an
# INTERFACE (header-only) library. DEPS are public (the module's headers include theirs);
# PRIVATE_DEPS are used by the sources only. Every module is installed and exported by the
# top-level CMakeLists.txt (the global property GARRT_MODULES lists them, in dependency order).
function(garrt_module name)
  cmake_parse_arguments(M "" "" "SOURCES;HEADERS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target garrt_${name})
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/garrt/${name}/*.hpp)
  if(EXISTS ${PROJECT_SOURCE_DIR}/include/garrt/${name}.hpp)
    list(APPEND headers ${PROJECT_SOURCE_DIR}/include/garrt/${name}.hpp)
  endif()
  list(APPEND headers ${M_HEADERS})
  if(M_SOURCES)
    add_library(${target} STATIC ${M_SOURCES})
    set(scope PUBLIC)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:garrt_build_flags> ${M_PRIVATE_DEPS})
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(garrt::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_sources(${target} ${scope} FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include FILES ${headers})
  target_link_libraries(${target} ${scope} ${M_DEPS})
  target_compile_features(${target} ${scope} cxx_std_17)
  set_property(GLOBAL APPEND PROPERTY GARRT_MODULES ${target})
endfunction()
