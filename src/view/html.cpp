// garrt::view: the self-contained HTML page.

#include "garrt/view/html.hpp"

#include "garrt/error.hpp"
#include "garrt/scene/render.hpp"

namespace garrt::view {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
  return s;
}


/// The JSON text with every "<" written "\u003c" (the same string to a JSON parser; outside strings
/// JSON has no "<"). Escaping "</" alone was not enough: "<!--" followed by "<script" anywhere in
/// the data puts the HTML tokenizer in the script's double-escaped state, where "</script>" no
/// longer ends the data block, and the page came out blank.
std::string embeddable(const nlohmann::json& data) {
  const std::string text = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

void write_html(std::ostream& out, const nlohmann::json& data, const std::string& script) {
  check_arg(data.is_object() && data.value("format", "") == "garrt-view", "garrt::view::write_html",
            "data is not a garrt-view document");
  check_arg(lower(script).find("</script") == std::string::npos, "garrt::view::write_html",
            "the script contains \"</script\"");
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>" << scene::markup_escaped(data.value("title", std::string("garrt-view"))) << "</title>\n</head>\n<body>\n"
      << "<script type=\"application/json\" id=\"garrt-data\">" << embeddable(data) << "</script>\n"
      << "<script>" << script << "</script>\n</body>\n</html>\n";
}

}  // namespace garrt::view
