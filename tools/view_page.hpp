#pragma once
// Writing a garrt-view page (garrt-view, garrt-scene --html): the data and the embedded viewer
// bundle in one HTML file, through AtomicFile like every other output.

#include <nlohmann/json.hpp>
#include <string>

#include "garrt/io/atomic_file.hpp"
#include "garrt/view/html.hpp"
#include "view_bundle.hpp"

namespace garrt::tools {

inline void write_view_page(const std::string& path, const nlohmann::json& data) {
  garrt::io::AtomicFile out(path);
  garrt::view::write_html(out.stream(), data, garrt::view::viewer_bundle());
  out.commit();
}

}  // namespace garrt::tools
