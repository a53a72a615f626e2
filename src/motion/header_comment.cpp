#include "header_comment.hpp"

#include <optional>
#include <utility>

#include "garrt/error.hpp"
#include "garrt/io/csv.hpp"

namespace garrt::motion::detail {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::string normalise_key(std::string_view key) {
  std::string k;
  for (const char c : trim(key)) {
    if (c == ' ' || c == '\t' || c == '-') {
      if (!k.empty() && k.back() != '_') k.push_back('_');
    } else {
      k.push_back(c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c);
    }
  }
  return k;
}

std::vector<CommentEntry> leading_comments(std::string_view text) {
  std::vector<CommentEntry> out;
  std::size_t pos = 0;
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) pos = 3;
  std::size_t line = 1;
  while (pos < text.size()) {
    std::size_t end = pos;
    while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
    const std::string_view raw = trim(text.substr(pos, end - pos));
    if (!raw.empty() && raw.front() != '#') break;
    if (!raw.empty()) {
      std::string_view body = raw.substr(1);
      while (!body.empty()) {
        const std::size_t semi = body.find(';');
        const std::string_view item = trim(body.substr(0, semi));
        body = semi == std::string_view::npos ? std::string_view() : body.substr(semi + 1);
        if (item.empty()) continue;
        const std::size_t sep = item.find_first_of(":=");
        CommentEntry e;
        e.line = line;
        if (sep == std::string_view::npos || sep == 0) {
          e.value = std::string(item);
        } else {
          e.key = normalise_key(item.substr(0, sep));
          e.value = std::string(trim(item.substr(sep + 1)));
        }
        out.push_back(std::move(e));
      }
    }
    // Line end: LF, CRLF or a lone CR.
    if (end < text.size() && text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n') ++end;
    pos = end + 1;
    ++line;
  }
  return out;
}

void once(std::size_t& first, const CommentEntry& e, const std::string& source, const char* what) {
  if (first != 0) {
    throw ParseError(garrt::detail::concat(source, ":", e.line, ": ", what, " given a second time (first on line ", first,
                                           ")"));
  }
  first = e.line;
}

bool is_units_key(const std::string& key) { return key == "units" || key == "position_units" || key == "unit"; }
bool is_angle_units_key(const std::string& key) { return key == "angle_units" || key == "angles"; }

LengthUnit parse_units_entry(const CommentEntry& e, const std::string& source) {
  const std::optional<LengthUnit> u = parse_length_unit(e.value);
  if (!u) {
    throw ParseError(garrt::detail::concat(source, ":", e.line, ": unknown units ", io::quote_for_message(e.value),
                                           " (mm, cm, m, in)"));
  }
  return *u;
}

bool parse_angle_units_entry(const CommentEntry& e, const std::string& source) {
  const std::string v = normalise_key(e.value);
  if (v == "deg" || v == "degrees" || v == "degree") return false;
  if (v == "rad" || v == "radians" || v == "radian") return true;
  throw ParseError(garrt::detail::concat(source, ":", e.line, ": unknown angle units ", io::quote_for_message(e.value),
                                         " (deg, rad)"));
}

}  // namespace garrt::motion::detail

