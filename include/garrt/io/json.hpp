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
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "garrt/error.hpp"

namespace garrt::io {

/// The deepest nesting of arrays and objects any JSON file may have (the formats need fewer than 10).
inline constexpr int kMaxJsonDepth = 1000;

/// nlohmann::json::parse(input), refusing nesting deeper than kMaxJsonDepth and a key given twice
/// in one object (nlohmann keeps the last and drops the other without a word: a density with
/// `"weight": 1, "weight": 2` was read as weight 2).
/// @param input anything nlohmann::json::parse reads (a string, a string_view's iterators given as
///        a pair through the overload below, a stream)
/// @param source the file name for messages
/// @param invalid the words after "SOURCE: " when the text is not JSON ("invalid JSON", "not JSON")
/// @throws ParseError "SOURCE: INVALID: <nlohmann's message>", "SOURCE: JSON nested deeper than 1000
///         levels" or "SOURCE: key \"K\" given twice in one object".
template <class... Input>
nlohmann::json parse_json(const std::string& source, const std::string& invalid, Input&&... input) {
  using Event = nlohmann::json::parse_event_t;
  struct TooDeep {};
  struct Duplicate {
    std::string key;
  };
  std::vector<std::set<std::string>> keys;  // the keys seen in each open object
  const nlohmann::json::parser_callback_t check = [&keys](int depth, Event event, nlohmann::json& parsed) {
    // depth is the number of enclosing arrays and objects: 0 for the root.
    if ((event == Event::object_start || event == Event::array_start) && depth >= kMaxJsonDepth) throw TooDeep{};
    if (event == Event::object_start) keys.emplace_back();
    if (event == Event::object_end && !keys.empty()) keys.pop_back();
    if (event == Event::key && !keys.empty() && !keys.back().insert(parsed.get<std::string>()).second)
      throw Duplicate{parsed.get<std::string>()};
    return true;
  };
  try {
    return nlohmann::json::parse(std::forward<Input>(input)..., check);
  } catch (const TooDeep&) {
    throw ParseError(source + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                     " levels of arrays and objects");
  } catch (const Duplicate& d) {
    throw ParseError(source + ": key " + nlohmann::json(d.key).dump() + " given twice in one object");
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw ParseError(source + ": " + invalid + ": " + e.what());
  }
}

}  // namespace garrt::io
