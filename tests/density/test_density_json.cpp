#include "garrt/density/density_json.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>

namespace {

using garrt::density::parse_density;

const char* kValid = R"({
  "format": "garrt-density", "version": 1, "units": "cm", "frame": "object",
  "orientation_model": "antipodal-vmf",
  "components": [
    { "weight": 0.5,
      "position": { "mean": [200, 200, 200], "covariance": [[1,0.1,0.1],[0.1,1,0.1],[0.1,0.1,1]] },
      "orientation": { "mean": [0, 0.707, 0.707, 0], "kappa": 200 } },
    { "weight": 1.5,
      "position": { "mean": [1, 2, 3], "covariance": [[2,0,0],[0,2,0],[0,0,2]] },
      "orientation": { "mean": [-1, 0, 0, 0], "kappa": 0 } } ],
  "fit": { "seed": 7 } })";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

// The message must name the source, the JSON path and the problem.
void expect_error(const std::string& text, const std::string& path, const std::string& what) {
  try {
    parse_density(text, "d.json");
    ADD_FAILURE() << "no error for " << path;
  } catch (const garrt::ParseError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("d.json: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
  }
}

TEST(DensityJson, ParsesAndNormalises) {
  const auto doc = parse_density(kValid, "d.json");
  const auto& m = doc.mixture;
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m.component(0).weight(), 0.25);
  EXPECT_NEAR(m.component(0).orientation().mean().norm(), 1.0, 1e-15);
  EXPECT_EQ(m.component(1).orientation().mean(), Eigen::Vector4d(1, 0, 0, 0));  // w ≥ 0 (antipodal)
  EXPECT_EQ(m.orientation_model(), garrt::density::OrientationModel::kAntipodalVmf);
  EXPECT_EQ(m.units(), "cm");
  EXPECT_EQ(doc.fit["seed"], 7);
}

TEST(DensityJson, RoundTripIsExact) {
  const auto doc = parse_density(kValid, "d.json");
  const auto again = parse_density(garrt::density::to_json(doc.mixture, doc.fit).dump(), "again");
  for (std::size_t j = 0; j < doc.mixture.size(); ++j) {
    const auto& a = doc.mixture.component(j);
    const auto& b = again.mixture.component(j);
    EXPECT_EQ(a.weight(), b.weight());
    EXPECT_EQ(a.position().mean(), b.position().mean());
    EXPECT_EQ(a.position().covariance(), b.position().covariance());
    EXPECT_EQ(a.orientation().mean(), b.orientation().mean());
    EXPECT_EQ(a.kappa(), b.kappa());
  }
  EXPECT_EQ(again.fit, doc.fit);
}

TEST(DensityJson, WritesAtomicallyAndReadsBack) {
  const auto dir = std::filesystem::temp_directory_path() / ("garrt_density_json_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto doc = parse_density(kValid, "d.json");
  garrt::density::write_density(dir / "out.json", doc.mixture, doc.fit);
  const auto back = garrt::density::read_density(dir / "out.json");
  EXPECT_EQ(back.mixture.component(1).position().mean(), doc.mixture.component(1).position().mean());
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);  // no temporary left behind
  EXPECT_THROW(garrt::density::read_density(dir / "missing.json"), garrt::IoError);
  std::filesystem::remove_all(dir);
}

TEST(DensityJson, ShippedSpecsAreValid) {
  for (const char* name : {"validation", "op", "oo", "opo"}) {
    const auto doc = garrt::density::read_density(std::string(GARRT_DATA_DIR) + "/synthetic/" + name + ".json");
    EXPECT_EQ(doc.mixture.size(), 3u) << name;
    EXPECT_EQ(doc.mixture.orientation_model(), garrt::density::OrientationModel::kVmf) << name;
    for (const auto& c : doc.mixture.components()) EXPECT_NEAR(c.weight(), 1.0 / 3.0, 1e-15) << name;
  }
}

TEST(DensityJson, BadInputNamesTheField) {
  expect_error("{ not json", "invalid JSON", "parse error");
  expect_error("[]", "(root)", "expected a JSON object");
  expect_error(replace(kValid, "\"garrt-density\"", "\"other\""), "format", "garrt-density");
  expect_error(replace(kValid, "\"version\": 1", "\"version\": 2"), "version", "unsupported");
  expect_error(replace(kValid, "\"antipodal-vmf\"", "\"fisher\""), "orientation_model", "fisher");
  expect_error(replace(kValid, "\"weight\": 0.5", "\"weight\": 0"), "components[0].weight", "must be > 0");
  expect_error(replace(kValid, "\"weight\": 1.5", "\"weight\": -1"), "components[1].weight", "must be > 0");
  expect_error(replace(kValid, "\"weight\": 0.5", "\"weight\": \"a\""), "components[0].weight", "expected a number");
  expect_error(replace(kValid, "\"kappa\": 200", "\"kappa\": -1"), "components[0].orientation.kappa", "must be >= 0");
  // The example of density_json.hpp's file comment, word for word.
  expect_error(replace(kValid, "\"kappa\": 200", "\"kappa\": -1"), "components[0].orientation.kappa: must be >= 0, got -1", "");
  expect_error(replace(kValid, "[0, 0.707, 0.707, 0]", "[0, 0, 0, 0]"), "components[0].orientation.mean",
               "zero-length");
  expect_error(replace(kValid, "[0, 0.707, 0.707, 0]", "[0, 0.707, 0.707]"), "components[0].orientation.mean",
               "array of 4");
  expect_error(replace(kValid, "[[2,0,0],[0,2,0],[0,0,2]]", "[[2,0,0],[0,-2,0],[0,0,2]]"),
               "components[1].position.covariance", "not positive definite");
  expect_error(replace(kValid, "[[2,0,0],[0,2,0],[0,0,2]]", "[[1,2,0],[2,1,0],[0,0,1]]"),
               "components[1].position.covariance", "not positive definite");
  expect_error(replace(kValid, "[[2,0,0],[0,2,0],[0,0,2]]", "[[2,1,0],[0,2,0],[0,0,2]]"),
               "components[1].position.covariance", "not symmetric");
  expect_error(replace(kValid, "\"mean\": [1, 2, 3]", "\"mean\": [1, 2, 1e999]"), "invalid JSON", "");
  expect_error(replace(kValid, "\"mean\": [1, 2, 3], ", ""), "components[1].position", "missing field 'mean'");
  expect_error(R"({"format": "garrt-density", "version": 1, "components": []})", "components", "non-empty");
}

// A covariance that passes the Cholesky test but not the Gaussian's (its symmetrised diagonal
// underflows to 0) is named by its field, not by the library class that refused it.
TEST(DensityJson, SubnormalCovarianceNamesTheField) {
  expect_error(replace(kValid, "[[2,0,0],[0,2,0],[0,0,2]]", "[[5e-324,0,0],[0,5e-324,0],[0,0,5e-324]]"),
               "components[1].position.covariance: not positive definite", "");
}

// formats.md: a quaternion is refused only when all zero; tiny and huge ones are normalised.
TEST(DensityJson, TinyAndHugeQuaternionsAreNormalised) {
  for (const char* q : {"[1e-200, 1e-200, 1e-200, 1e-200]", "[1e308, 1e308, 1e308, 1e308]", "[0, 0, 5e-324, 0]"}) {
    const auto doc = parse_density(replace(kValid, "[0, 0.707, 0.707, 0]", q), "d.json");
    const auto& m = doc.mixture.component(0).orientation().mean();
    EXPECT_NEAR(m.norm(), 1.0, 1e-15) << q;
    EXPECT_TRUE(m.allFinite()) << q;
  }
  const auto doc = parse_density(replace(kValid, "[0, 0.707, 0.707, 0]", "[1e-200, 1e-200, 1e-200, 1e-200]"), "d.json");
  EXPECT_NEAR(doc.mixture.component(0).orientation().mean()[0], 0.5, 1e-15);
}

std::string nested_fit(int levels, bool arrays) {
  std::string fit;
  for (int i = 0; i < levels; ++i) fit += arrays ? "[" : "{\"a\":";
  fit += "1";
  for (int i = 0; i < levels; ++i) fit += arrays ? "]" : "}";
  return replace(kValid, "{ \"seed\": 7 }", fit);
}

// A fit record nested 50,000 deep overflowed the stack (nlohmann copies and compares by recursion):
// nesting beyond io::kMaxJsonDepth is refused while parsing.
TEST(DensityJson, DeepNestingIsRefusedWhileParsing) {
  // The root object is one level, so a fit of 999 levels makes 1000 in all.
  EXPECT_NO_THROW(parse_density(nested_fit(999, false), "d.json"));
  EXPECT_NO_THROW(parse_density(nested_fit(999, true), "d.json"));
  for (const auto& [levels, arrays] : {std::pair{1000, false}, {1000, true}, {50000, false}, {300000, true}}) {
    try {
      parse_density(nested_fit(levels, arrays), "d.json");
      ADD_FAILURE() << levels;
    } catch (const garrt::ParseError& e) {
      EXPECT_EQ(std::string(e.what()), "d.json: JSON nested deeper than 1000 levels of arrays and objects");
    }
  }
}

// nlohmann keeps the last of two equal keys and drops the other without a word: a component with
// "weight": 1, "weight": 2 was read as weight 2. Every JSON input (io::parse_json) refuses it.
TEST(DensityJson, AKeyGivenTwiceInOneObjectIsRefused) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"\"weight\": 0.5", "\"weight\": 0.5, \"weight\": 2"},
                                 {"\"format\": \"garrt-density\"", "\"format\": \"garrt-density\", \"format\": \"garrt-density\""}}) {
    const std::string text = replace(kValid, from, to);
    ASSERT_NE(text, kValid) << from;
    try {
      parse_density(text, "d.json");
      ADD_FAILURE() << to;
    } catch (const garrt::ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("d.json: key \"" + std::string(from.substr(1, from.find('"', 1) - 1)) + "\" given twice in one object"),
                std::string::npos)
          << e.what();
    }
  }
  // The same key in two objects is no repetition.
  EXPECT_NO_THROW(parse_density(kValid, "d.json"));
}

// fit.object is a name (garrt-plan and garrt-view compare it with a scene's): refused otherwise on
// read, and on write, so that no file is written that its reader refuses.
TEST(DensityJson, FitObjectIsANameOnReadAndWrite) {
  const auto doc = parse_density(kValid, "d.json");
  for (const nlohmann::json& bad : {nlohmann::json(5), nlohmann::json(nullptr), nlohmann::json(""), nlohmann::json("a\nb")}) {
    nlohmann::json fit = {{"object", bad}};
    EXPECT_THROW(garrt::density::to_json(doc.mixture, fit), garrt::InvalidArgument) << bad.dump();
    const std::string text = replace(kValid, "\"fit\": { \"seed\": 7 }", "\"fit\": { \"object\": " + bad.dump() + " }");
    try {
      parse_density(text, "d.json");
      ADD_FAILURE() << bad.dump();
    } catch (const garrt::ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("d.json: fit.object: "), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(garrt::density::to_json(doc.mixture, {{"object", "mug"}})["fit"]["object"], "mug");
}

}  // namespace
