#include "header_comment.hpp"

#include <utility>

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

}  // namespace garrt::motion::detail

