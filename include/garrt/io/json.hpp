#pragma once
/// @file
/// Parsing JSON with a bound on nesting (header-only; needs nlohmann_json, which every module that
/// reads JSON links).
///
/// nlohmann::json parses iteratively, but copying, comparing and dumping a value recurse once per
/// level: a file of 300 kB nested 50,000 deep (`{"a":{"a":...}}`) overflowed the stack of
/// garrt-sample and garrt-predict. parse_json refuses nesting deeper than kMaxJsonDepth while
/// parsing, before the deep value is built.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "garrt/error.hpp"

namespace garrt::io {

/// The deepest nesting of arrays and objects any JSON file may have (the formats need fewer than 10).
inline constexpr int kMaxJsonDepth = 1000;

/// nlohmann::json::parse(input), refusing nesting deeper than kMaxJsonDepth.
/// @param input anything nlohmann::json::parse reads (a string, a string_view's iterators given as
///        a pair through the overload below, a stream)
/// @param source the file name for messages
/// @param invalid the words after "SOURCE: " when the text is not JSON ("invalid JSON", "not JSON")
/// @throws ParseError "SOURCE: INVALID: <nlohmann's message>" or "SOURCE: JSON nested deeper than 1000 levels".
template <class... Input>
nlohmann::json parse_json(const std::string& source, const std::string& invalid, Input&&... input) {
  struct TooDeep {};
  const nlohmann::json::parser_callback_t limit = [](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
    // depth is the number of enclosing arrays and objects: 0 for the root.
    if ((event == nlohmann::json::parse_event_t::object_start || event == nlohmann::json::parse_event_t::array_start) &&
        depth >= kMaxJsonDepth)
      throw TooDeep{};
    return true;
  };
  try {
    return nlohmann::json::parse(std::forward<Input>(input)..., limit);
  } catch (const TooDeep&) {
    throw ParseError(source + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                     " levels of arrays and objects");
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw ParseError(source + ": " + invalid + ": " + e.what());
  }
}

}  // namespace garrt::io
