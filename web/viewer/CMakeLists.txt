# The viewer's JavaScript (docs/viewer.md): `npm ci` installs three.js, esbuild and puppeteer-core
# exactly as package-lock.json pins them (into the build tree, not the sources), esbuild bundles
# src/ into one minified script, and scripts/embed.mjs turns it into a C++ source of the static
# library garrt_view_bundle (view_bundle.hpp), which garrt-view and garrt-scene link.
set(viewer_npm ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(viewer_stamp ${viewer_npm}/node_modules/.package-lock.json)
file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)

add_custom_command(OUTPUT ${viewer_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${viewer_npm}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
          ${viewer_npm}
  COMMAND ${GARRT_NPM} ci --no-audit --no-fund --prefer-offline --loglevel=error
  WORKING_DIRECTORY ${viewer_npm}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "viewer: npm ci (three.js, esbuild, puppeteer-core as pinned by package-lock.json)")

add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer.js
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${viewer_npm}/node_modules
          ${viewer_npm}/node_modules/.bin/esbuild ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js --bundle --minify
          --format=iife --target=es2020 --log-level=warning --outfile=${CMAKE_CURRENT_BINARY_DIR}/viewer.js
  DEPENDS ${viewer_sources} ${viewer_stamp}
  COMMENT "viewer: esbuild bundle of web/viewer/src")

add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp
  COMMAND ${GARRT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/embed.mjs ${CMAKE_CURRENT_BINARY_DIR}/viewer.js
          ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/scripts/embed.mjs
  COMMENT "viewer: embedding the bundle as C++")

add_library(garrt_view_bundle STATIC ${CMAKE_CURRENT_BINARY_DIR}/viewer_bundle.cpp)
target_include_directories(garrt_view_bundle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(garrt_view_bundle PUBLIC cxx_std_17)
set(GARRT_VIEWER_NODE_MODULES ${viewer_npm}/node_modules PARENT_SCOPE)
