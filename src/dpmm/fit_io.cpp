#include "garrt/dpmm/fit_io.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "garrt/error.hpp"
#include "garrt/io/atomic_file.hpp"
#include "garrt/io/csv.hpp"

namespace garrt::dpmm {

std::string unmet_checks(const nlohmann::json& diagnostics, double rhat_target, double min_ess) {
  const std::pair<const char*, const char*> names[] = {{"k", "K"}, {"log_posterior", "the log-posterior"}, {"alpha", "alpha"}};
  std::ostringstream rhat, ess;
  rhat.precision(3);
  rhat << std::fixed;
  ess << std::fixed;
  ess.precision(0);
  const auto value = [&](const char* kind, const char* key) {
    const auto k = diagnostics.find(kind);
    if (k == diagnostics.end() || !k->contains(key) || !(*k)[key].is_number()) return std::optional<double>();
    return std::optional<double>((*k)[key].get<double>());
  };
  bool any = false;
  for (const auto& [key, label] : names) {
    const auto r = value("rhat", key), e = value("ess", key);
    any = any || r || e;
    if (r && !(*r < rhat_target)) rhat << (rhat.tellp() > 0 ? ", of " : "split R-hat of ") << label << ' ' << *r;
    if (e && !(*e >= min_ess)) ess << (ess.tellp() > 0 ? ", of " : "bulk ESS of ") << label << ' ' << *e;
  }
  if (rhat.tellp() == 0 && ess.tellp() == 0)
    return any ? "the final diagnostics (over the draws after the burn-in) pass, but no check of the rule during "
                 "the run (over the second half of the draws) did"
               : "too few draws to check";
  std::ostringstream out;
  if (rhat.tellp() > 0) out << rhat.str() << " (need < " << rhat_target << ')';
  if (rhat.tellp() > 0 && ess.tellp() > 0) out << "; ";
  if (ess.tellp() > 0) out << ess.str() << " (need >= " << min_ess << ')';
  return out.str();
}

std::vector<std::size_t> select_rows(const io::PoseTable& table, std::optional<double> min_quality,
                                     const std::string& source) {
  std::vector<std::size_t> rows;
  if (table.size() == 0) throw ParseError(source + ": no poses to fit (the file has a header and no rows)");
  if (min_quality) {
    if (!table.has_quality()) throw ParseError(source + ": --min-quality given but the file has no 'quality' column");
    for (std::size_t i = 0; i < table.size(); ++i)
      if (table.quality[i] >= *min_quality) rows.push_back(i);
    if (rows.empty()) {
      throw ParseError(source + ": no pose has quality >= " + io::format_double(*min_quality) + " (of " +
                       std::to_string(table.size()) + " rows)");
    }
  } else {
    for (std::size_t i = 0; i < table.size(); ++i) rows.push_back(i);
  }
  // Positions beyond ±kMaxPositionCoordinate would overflow the sums of squares behind Σ_y.
  for (std::size_t r : rows) {
    const Eigen::Vector3d& y = table.poses[r].position;
    for (int c = 0; c < 3; ++c) {
      if (std::fabs(y[c]) <= kMaxPositionCoordinate) continue;
      // file:line: column, as the CSV reader's messages (a table without line numbers: row N)
      const std::string where = table.lines.empty() ? ": row " + std::to_string(r + 1) : ":" + std::to_string(table.lines[r]);
      throw ParseError(source + where + ": column " + "xyz"[c] + ": " + io::format_double(y[c]) +
                       " is beyond the fit's range of positions, |x|, |y|, |z| <= " +
                       io::format_double(kMaxPositionCoordinate) + " (rescale the data or drop the row)");
    }
  }
  return rows;
}

void write_trace_csv(const std::filesystem::path& path, const std::vector<TraceRow>& trace) {
  io::AtomicFile f(path);
  auto& os = f.stream();
  os << "iteration,chain,k,k_above_min_weight,alpha,beta,log_likelihood,log_posterior,seconds\n";
  for (const auto& r : trace) {
    os << r.iteration << ',' << r.chain << ',' << r.k << ',' << r.k_above << ',' << io::format_double(r.alpha) << ','
       << io::format_double(r.beta) << ','
       << io::format_double(r.log_likelihood) << ',' << io::format_double(r.log_posterior) << ','
       << io::format_double(r.seconds) << '\n';
  }
  f.commit();
}

std::vector<double> membership(const density::Mixture& m, const geometry::Pose& pose) {
  std::vector<double> lp(m.size());
  double mx = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < m.size(); ++j) {
    lp[j] = m.component_log_pdf(j, pose.position, pose.orientation);
    mx = std::max(mx, lp[j]);
  }
  // Every component's density underflows to 0 (a position ~1e155 from the means, whose squared
  // distance overflows): the probabilities would be 0/0.
  if (!(mx > -std::numeric_limits<double>::infinity())) {
    std::ostringstream os;
    os.precision(6);
    os << "the pose at (" << pose.position[0] << ", " << pose.position[1] << ", " << pose.position[2]
       << ") has density 0 under every component (too far from all of them to weigh them)";
    throw InvalidArgument(os.str());
  }
  double s = 0.0;
  for (double& v : lp) s += (v = std::exp(v - mx));
  for (double& v : lp) v /= s;
  return lp;
}

void check_assignment_columns(const io::PoseTable& table, const std::string& source, const std::string& option,
                              bool log_density) {
  for (const std::string& name : table.extra_names) {
    const bool p_digits = name.size() > 1 && name[0] == 'p' && name.find_first_not_of("0123456789", 1) == std::string::npos;
    if (name == "cluster" || p_digits || (log_density && name == "log_density")) {
      throw ParseError((option.empty() ? "" : option + ": ") + source + ": column '" + name +
                       "': the output adds a column of this name; rename it");
    }
  }
}

void write_assignments_csv(const std::filesystem::path& path, const io::PoseTable& table,
                           const std::vector<std::size_t>& rows, const density::Mixture& m, bool log_density) {
  io::AtomicFile f(path);
  auto& os = f.stream();
  std::vector<std::string> header = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  if (table.has_quality()) header.push_back("quality");
  header.insert(header.end(), table.extra_names.begin(), table.extra_names.end());
  header.push_back("cluster");
  for (std::size_t j = 0; j < m.size(); ++j) header.push_back("p" + std::to_string(j));
  if (log_density) header.push_back("log_density");
  io::write_csv_row(os, header);
  std::vector<std::string> fields;
  for (std::size_t r : rows) {
    const auto& p = table.poses[r];
    fields.clear();
    for (double v : {p.position[0], p.position[1], p.position[2], p.orientation[0], p.orientation[1], p.orientation[2],
                     p.orientation[3]})
      fields.push_back(io::format_double(v));
    if (table.has_quality()) fields.push_back(io::format_double(table.quality[r]));
    if (r < table.extra_values.size())
      for (const auto& e : table.extra_values[r]) fields.push_back(e);
    std::vector<double> pm;
    try {
      pm = membership(m, p);
    } catch (const InvalidArgument& e) {
      const std::string where = r < table.lines.size() ? "line " + std::to_string(table.lines[r]) : "row " + std::to_string(r + 1);
      throw InvalidArgument(where + ": " + e.what());
    }
    fields.push_back(std::to_string(std::max_element(pm.begin(), pm.end()) - pm.begin()));
    for (double v : pm) fields.push_back(io::format_double(v));
    if (log_density) fields.push_back(io::format_double(m.log_pdf(p.position, p.orientation)));
    io::write_csv_row(os, fields);
  }
  f.commit();
}

}  // namespace garrt::dpmm
