# garrt_add_tool(<name>): a thin CLI11 front end in tools/<name>.cpp.
function(garrt_add_tool name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE garrt::core CLI11::CLI11 garrt_build_flags ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

find_package(Threads REQUIRED)
garrt_add_tool(garrt-sample)
garrt_add_tool(garrt-fit)
