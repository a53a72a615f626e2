// Fuzz target: the density JSON (density::parse_density, docs/formats.md). A density that parses
// must also sample (plain and truncated) and evaluate without hanging or failing.
#include <cmath>

#include "fuzz_driver.hpp"
#include "garrt/density/density_json.hpp"
#include "garrt/density/sampling.hpp"

const std::vector<std::string> garrt::fuzz::kTokens = {
    "{", "}", "[", "]", ",", ":", "\"", "null", "true", "1e308", "1e-308", "-1", "0", "\"weight\"", "\"kappa\"",
    "\"covariance\"", "\"mean\"", "\"components\"", "\"orientation_model\"", "\"vmf\"", "\\u0000"};

void garrt::fuzz::one_input(std::string_view input) {
  const auto doc = density::parse_density(std::string(input), "fuzz.json");
  density::SampleOptions o;
  o.count = 20;
  for (bool truncate : {false, true}) {
    o.truncate = truncate;
    for (const auto& s : density::sample_poses(doc.mixture, o).samples) {
      if (!s.pose.position.allFinite() || !s.pose.orientation.allFinite()) throw std::logic_error("non-finite sample");
      if (std::isnan(doc.mixture.log_pdf(s.pose.position, s.pose.orientation))) throw std::logic_error("NaN density");
    }
  }
}
