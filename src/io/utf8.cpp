// UTF-8 validation and replacement (RFC 3629, table 3-7 of the Unicode standard).

#include "garrt/io/utf8.hpp"

namespace garrt::io {

namespace {

bool continuation(unsigned char c) { return c >= 0x80 && c <= 0xbf; }

/// The length of the valid UTF-8 sequence at text[i], or 0 when none starts there.
std::size_t sequence_at(std::string_view text, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[i + k]); };
  const unsigned char c = byte(0);
  if (c < 0x80) return 1;
  const std::size_t left = text.size() - i;
  if (c >= 0xc2 && c <= 0xdf) return left >= 2 && continuation(byte(1)) ? 2 : 0;
  if (c >= 0xe0 && c <= 0xef) {
    if (left < 3 || !continuation(byte(2))) return 0;
    const unsigned char c1 = byte(1);
    const bool ok = c == 0xe0 ? (c1 >= 0xa0 && c1 <= 0xbf) : c == 0xed ? (c1 >= 0x80 && c1 <= 0x9f) : continuation(c1);
    return ok ? 3 : 0;
  }
  if (c >= 0xf0 && c <= 0xf4) {
    if (left < 4 || !continuation(byte(2)) || !continuation(byte(3))) return 0;
    const unsigned char c1 = byte(1);
    const bool ok = c == 0xf0 ? (c1 >= 0x90 && c1 <= 0xbf) : c == 0xf4 ? (c1 >= 0x80 && c1 <= 0x8f) : continuation(c1);
    return ok ? 4 : 0;
  }
  return 0;
}

}  // namespace

bool is_valid_utf8(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = sequence_at(text, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

std::string utf8_replaced(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = sequence_at(text, i);
    if (n == 0) {
      out += "\xef\xbf\xbd";
      ++i;
      continue;
    }
    out.append(text.substr(i, n));
    i += n;
  }
  return out;
}

}  // namespace garrt::io
