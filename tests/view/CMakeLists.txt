# garrt::view: the exported data (unit tests), garrt-view as a user runs it, and the pages in a
# real browser (headless Chromium; skipped with a message when it is not installed).
garrt_add_test(view test_view_data.cpp test_html.cpp test_garrt_view.cpp)
target_link_libraries(test_view PRIVATE garrt::view)
target_compile_definitions(test_view PRIVATE GARRT_VIEW_EXE="$<TARGET_FILE:garrt-view>"
                                             GARRT_SCENE_EXE="$<TARGET_FILE:garrt-scene>")
add_dependencies(test_view garrt-view garrt-scene)

if(GARRT_BUILD_PLANNING)
  find_program(GARRT_CHROMIUM NAMES chromium chromium-browser)
  if(NOT GARRT_CHROMIUM)
    message(STATUS "garrt-view: chromium not found: the browser tests (view.browser) will report SKIPPED")
    set(GARRT_CHROMIUM /usr/bin/chromium)
  endif()
  set(pages ${CMAKE_CURRENT_BINARY_DIR}/pages)
  add_test(NAME view.browser_pages
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_pages.sh $<TARGET_FILE:garrt-view> $<TARGET_FILE:garrt-plan>
                   ${PROJECT_SOURCE_DIR}/data ${pages})
  set_tests_properties(view.browser_pages PROPERTIES FIXTURES_SETUP view_pages LABELS browser TIMEOUT 120)
  add_test(NAME view.browser COMMAND ${GARRT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
           --node-modules ${GARRT_VIEWER_NODE_MODULES} --chromium ${GARRT_CHROMIUM}
           ${pages}/env1.html ${pages}/env4.html)
  set_tests_properties(view.browser PROPERTIES FIXTURES_REQUIRED view_pages LABELS browser TIMEOUT 180
                                               SKIP_RETURN_CODE 77)
endif()
