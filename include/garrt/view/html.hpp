#pragma once
/// @file
/// One self-contained HTML page: the viewer's script and the data it shows, nothing fetched.

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

namespace garrt::view {

/// Writes the page: `data` (a garrt-view document, view_data.hpp) in a
/// <script type="application/json" id="garrt-data"> element, then `script` (the viewer bundle).
/// "</" in the data is written "<\/" so that no string can end the element.
/// @throws InvalidArgument if `script` contains "</script" or `data` is not a garrt-view document.
void write_html(std::ostream& out, const nlohmann::json& data, const std::string& script);

}  // namespace garrt::view
