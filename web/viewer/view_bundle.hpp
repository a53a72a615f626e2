#pragma once
// The viewer's JavaScript bundle (three.js and web/viewer/src, minified by esbuild at build time),
// compiled into the target garrt_view_bundle by web/viewer/CMakeLists.txt.

#include <string>

namespace garrt::view {

/// The bundle's text: one IIFE script, free of "</script".
const std::string& viewer_bundle();

}  // namespace garrt::view
