#pragma once
// Private helper of the YAML readers (scene, object, gripper): typed field access whose errors
// read "<file>:<line>: <field>: <what>" with the line of the offending node (yaml-cpp Mark).
// Not installed; yaml-cpp stays out of the public headers.

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "garrt/constants.hpp"
#include "garrt/error.hpp"
#include "garrt/io/csv.hpp"

namespace garrt::detail {

/// Parser events of a YAML text, checked for what yaml-cpp's node graph cannot survive: an alias
/// inside the node it names (`a: &x [*x]`, a cycle that every walk over the nodes followed until
/// the stack overflowed: a segmentation fault) and a document of more than kMaxNodes nodes once its
/// aliases are expanded (a "billion laughs" file of 400 bytes took 14 s to be refused, one level
/// more never ended). Each node counts once per place it appears, an alias as its whole node.
class YamlAliasCheck : public YAML::EventHandler {
 public:
  static constexpr std::size_t kMaxNodes = 100000;
  explicit YamlAliasCheck(std::string source) : source_(std::move(source)) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, 1); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    leaf(mark, anchor, 1);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const Open& o : open_)
      if (o.anchor == anchor && anchor != YAML::NullAnchor)
        fail(mark, "an alias inside the node it refers to (a cycle)");
    const auto it = size_.find(anchor);
    leaf(mark, YAML::NullAnchor, it == size_.end() ? 1 : it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnSequenceEnd() override { end(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    start(mark, anchor);
  }
  void OnMapEnd() override { end(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::size_t nodes;
  };
  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const {
    throw ParseError(garrt::detail::concat(source_, ":", mark.line + 1, ": YAML: ", what));
  }
  void count(const YAML::Mark& mark, std::size_t n) {
    total_ += n;
    if (total_ > kMaxNodes || n > kMaxNodes)
      fail(mark, garrt::detail::concat("the document, its aliases expanded, has more than ", kMaxNodes, " nodes"));
    if (!open_.empty()) open_.back().nodes += n;
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, std::size_t n) {
    count(mark, n);
    if (anchor != YAML::NullAnchor) size_[anchor] = n;
  }
  void start(const YAML::Mark& mark, YAML::anchor_t anchor) {
    count(mark, 1);
    open_.push_back({anchor, 1});
  }
  void end() {
    const Open o = open_.back();
    open_.pop_back();
    if (o.anchor != YAML::NullAnchor) size_[o.anchor] = o.nodes;
    if (!open_.empty()) open_.back().nodes += o.nodes - 1;  // its own start was counted there already
  }

  std::string source_;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, std::size_t> size_;
  std::size_t total_ = 0;
};

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  const std::string& source() const { return source_; }

  /// Parses a document; syntax errors become "<file>:<line>: YAML: <what>".
  YAML::Node load(const std::string& text) const {
    check_no_control_bytes(text);
    try {
      std::istringstream in(text);
      YAML::Parser parser(in);
      YamlAliasCheck aliases(source_);
      while (parser.HandleNextDocument(aliases)) {
      }
      YAML::Node root = YAML::Load(text);
      if (!root.IsDefined() || root.IsNull()) throw ParseError(source_ + ":1: document: empty file");
      if (!root.IsMap()) fail(root, "document", "expected a mapping of fields");
      check_no_duplicate_keys(root, "");
      return root;
    } catch (const YAML::ParserException& e) {
      throw ParseError(garrt::detail::concat(source_, ":", e.mark.line + 1, ": YAML: ", e.msg));
    }
  }

  /// Fails on a control byte other than tab, LF and CR, at its line and column, before yaml-cpp
  /// sees it (YAML allows none; yaml-cpp took a NUL for the end of the text or quoted a raw byte
  /// in its message, "unknown escape character: \x04").
  void check_no_control_bytes(const std::string& text) const {
    if (text.rfind("\xff\xfe", 0) == 0 || text.rfind("\xfe\xff", 0) == 0 || text.rfind(std::string("\0\0\xfe\xff", 4), 0) == 0)
      throw ParseError(source_ + ":1: YAML: the file is UTF-16 or UTF-32 (it starts with a byte-order mark): save it as UTF-8");
    std::size_t line = 1, column = 1;
    for (const char c : text) {
      const auto u = static_cast<unsigned char>(c);
      if ((u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f) {
        constexpr char kHex[] = "0123456789abcdef";
        const std::string byte = {'0', 'x', kHex[u >> 4], kHex[u & 15]};
        throw ParseError(garrt::detail::concat(source_, ":", line, ": YAML: control byte ", byte, " at column ", column,
                                               " (a YAML file has no control characters but tab, CR and LF)"));
      }
      ++column;
      if (c == '\n') {
        ++line;
        column = 1;
      }
    }
  }

  /// Fails on a key given twice in one mapping (yaml-cpp keeps both and a lookup sees one of them,
  /// so the other value would be dropped without a word), at the second one's line.
  void check_no_duplicate_keys(const YAML::Node& node, const std::string& field) const {
    if (node.IsSequence()) {
      for (std::size_t i = 0; i < node.size(); ++i) check_no_duplicate_keys(node[i], field + "[" + std::to_string(i) + "]");
    }
    if (!node.IsMap()) return;
    std::vector<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
      if (it->first.IsScalar() && std::find(seen.begin(), seen.end(), key) != seen.end()) {
        fail(it->first, join(field, key), "given twice in one mapping");
      }
      seen.push_back(key);
      check_no_duplicate_keys(it->second, join(field, key));
    }
  }

  int line(const YAML::Node& node) const {
    const YAML::Mark m = node.Mark();
    return m.is_null() ? 0 : m.line + 1;
  }

  [[noreturn]] void fail(const YAML::Node& at, const std::string& field, const std::string& what) const {
    fail_line(line(at), field, what);
  }
  /// The field and what is wrong with control bytes escaped (io::escape_control_bytes): a value's
  /// escapes ("\0", "\e[31m" in a quoted scalar) reach the message otherwise, cutting it short or
  /// driving a terminal.
  [[noreturn]] void fail_line(int line_number, const std::string& field, const std::string& what) const {
    throw ParseError(garrt::detail::concat(source_, ":", line_number, ": ", io::escape_control_bytes(field), ": ",
                                           io::escape_control_bytes(what)));
  }

  void expect_map(const YAML::Node& node, const std::string& field) const {
    if (!node.IsMap()) fail(node, field, "expected a mapping");
  }

  /// Fails on keys not in `allowed` (catches typos such as "bxo:").
  void check_keys(const YAML::Node& map, const std::string& field, std::initializer_list<const char*> allowed) const {
    expect_map(map, field);
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.Scalar();
      bool ok = false;
      std::string list;
      for (const char* a : allowed) {
        ok = ok || key == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!ok) fail(it->first, join(field, key), "unknown field (expected one of: " + list + ")");
    }
  }

  /// The member `key` of `map`, failing at the map's line when it is missing.
  YAML::Node require(const YAML::Node& map, const std::string& field, const char* key) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) fail(map, join(field, key), "missing");
    return n;
  }

  static bool has(const YAML::Node& map, const char* key) {
    const YAML::Node n = map[key];
    return n.IsDefined() && !n.IsNull();
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a number");
    double x = 0.0;
    if (!YAML::convert<double>::decode(node, x)) fail(node, field, "not a number: '" + node.Scalar() + "'");
    if (!std::isfinite(x)) fail(node, field, "not finite: '" + node.Scalar() + "'");
    return x;
  }

  double positive(const YAML::Node& node, const std::string& field) const {
    const double x = number(node, field);
    if (!(x > 0.0)) fail(node, field, garrt::detail::concat("must be > 0, got ", x));
    return x;
  }

  /// The optional `units` and `scale` keys of a mesh entry (`field` its path, "" at the top): the
  /// unit's name (default "m"; `unit_scale` gives metres per unit, 0 for an unknown name) and the
  /// factor (default 1, > 0). @returns metres per file coordinate, unit_scale(units) · scale.
  template <class UnitScale>
  double mesh_scale(const YAML::Node& map, const std::string& field, UnitScale unit_scale, std::string& units,
                    double& factor) const {
    units = "m";
    factor = 1.0;
    if (has(map, "units")) {
      units = string(map["units"], join(field, "units"));
      if (!(unit_scale(units) > 0.0)) fail(map["units"], join(field, "units"), "must be m, cm or mm, got '" + units + "'");
    }
    if (has(map, "scale")) factor = positive(map["scale"], join(field, "scale"));
    return unit_scale(units) * factor;
  }

  int integer(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected an integer");
    long long v = 0;
    if (!YAML::convert<long long>::decode(node, v)) fail(node, field, "not an integer: '" + node.Scalar() + "'");
    if (v < -1000000000LL || v > 1000000000LL) fail(node, field, "out of range: '" + node.Scalar() + "'");
    return static_cast<int>(v);
  }

  std::string string(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(node, field, "expected a string");
    return node.Scalar();
  }

  /// A name: one line of text, no control characters (names go into CSV comment lines, SVG, logs;
  /// a YAML block scalar `name: |` ends in a newline).
  std::string name(const YAML::Node& node, const std::string& field) const {
    const std::string s = string(node, field);
    for (const char c : s) {
      const auto u = static_cast<unsigned char>(c);
      if (u < 0x20 || u == 0x7f) fail(node, field, "a name must be one line without control characters");
    }
    if (s.empty()) fail(node, field, "a name must not be empty");
    return s;
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence()) fail(node, field, "expected a sequence of numbers [a, b, ...]");
    std::vector<double> out;
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(number(node[i], index(field, i)));
    return out;
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& field) const {
    if (!node.IsSequence() || node.size() != 3) fail(node, field, "expected a sequence of 3 numbers [x, y, z]");
    return Eigen::Vector3d(number(node[0], index(field, 0)), number(node[1], index(field, 1)),
                           number(node[2], index(field, 2)));
  }

  Eigen::Vector3d positive3(const YAML::Node& node, const std::string& field) const {
    const Eigen::Vector3d v = vector3(node, field);
    for (std::size_t i = 0; i < 3; ++i) {
      if (!(v[static_cast<Eigen::Index>(i)] > 0.0)) fail(node[i], index(field, i), "must be > 0");
    }
    return v;
  }

  /// A vector3 whose entries are at most 10⁶ in magnitude (a scene's xyz of 1e300 m gave a TCP
  /// "inf to inf m from the robot base", an rpy of 1e300 degrees any rotation at all).
  Eigen::Vector3d bounded3(const YAML::Node& node, const std::string& field, const char* unit) const {
    constexpr double bound = 1e6;
    const Eigen::Vector3d v = vector3(node, field);
    for (std::size_t i = 0; i < 3; ++i) {
      if (std::abs(v[static_cast<Eigen::Index>(i)]) > bound) {
        fail(node[i], index(field, i), std::string("beyond ±1e6 ") + unit);
      }
    }
    return v;
  }

  /// { xyz: [x, y, z] (m, |x| ≤ 10⁶), rpy: [roll, pitch, yaw] (degrees, |r| ≤ 10⁶, URDF order
  /// R = Rz·Ry·Rx) }, both optional.
  Eigen::Isometry3d pose(const YAML::Node& node, const std::string& field) const {
    check_keys(node, field, {"xyz", "rpy"});
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    if (has(node, "xyz")) t.translation() = bounded3(node["xyz"], join(field, "xyz"), "m");
    if (has(node, "rpy")) {
      const Eigen::Vector3d rpy = bounded3(node["rpy"], join(field, "rpy"), "degrees") * (kPi / 180.0);
      t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
    }
    return t;
  }

  /// Checks "format: <format>" and "version: 1".
  void check_format(const YAML::Node& root, const char* format) const {
    const YAML::Node f = require(root, "", "format");
    if (string(f, "format") != format) fail(f, "format", std::string("expected '") + format + "', got '" + f.Scalar() + "'");
    const YAML::Node v = require(root, "", "version");
    if (integer(v, "version") != 1) fail(v, "version", "unsupported version '" + v.Scalar() + "' (this build reads 1)");
  }

  static std::string join(const std::string& field, const std::string& key) { return field.empty() ? key : field + "." + key; }
  static std::string index(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

 private:
  std::string source_;
};

}  // namespace garrt::detail
