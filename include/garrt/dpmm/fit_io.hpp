#pragma once
/// @file
/// Files around a fit: choosing the rows to fit from a pose table, the trace CSV and the
/// assignments CSV (input columns + cluster + membership probabilities).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "garrt/density/mixture.hpp"
#include "garrt/dpmm/fit.hpp"
#include "garrt/geometry/pose.hpp"
#include "garrt/io/pose_csv.hpp"

namespace garrt::dpmm {

/// The rows of `table` to fit: all, or those with quality ≥ min_quality.
/// @throws ParseError naming `source` when min_quality is given and the file has no quality
///         column, when no row is left to fit, or naming the line and column of a selected row
///         with a position coordinate beyond ±kMaxPositionCoordinate (make_fit_data).
std::vector<std::size_t> select_rows(const io::PoseTable& table, std::optional<double> min_quality,
                                     const std::string& source);

/// Trace CSV: iteration,chain,k,k_above_min_weight,alpha,log_likelihood,log_posterior,seconds.
void write_trace_csv(const std::filesystem::path& path, const std::vector<TraceRow>& trace);

/// The checks of the stopping rule (docs/fitting.md) that a fit record's `diagnostics` fail, with
/// their values: "split R-hat of K 2.110, of the log-posterior 2.392 (need < 1.01); bulk ESS of K 5
/// (need >= 100)"; "too few draws to check" when no check has a value; when every check with a
/// value passes (a --burn-in other than the rule's window), that the final diagnostics pass but no
/// check of the rule during the run did.
std::string unmet_checks(const nlohmann::json& diagnostics, double rhat_target, double min_ess);

/// p(component j | pose) under the mixture, for every component.
std::vector<double> membership(const density::Mixture& m, const geometry::Pose& pose);

/// Refuses a table with a column the assignments CSV adds after the input's (docs/formats.md: a
/// column name appears once): `cluster`, `p` followed by digits (any K: the refusal comes before the
/// fit) and, when `log_density`, `log_density`.
/// @throws ParseError "OPTION: SOURCE: column 'NAME': ..." (OPTION omitted when empty).
void check_assignment_columns(const io::PoseTable& table, const std::string& source, const std::string& option,
                              bool log_density);

/// Assignments CSV: every listed row's input columns, then `cluster` (the index of the most probable
/// component of the density), `p0..p{K−1}` (membership probabilities) and, when `log_density`,
/// `log_density` (Mixture::log_pdf). garrt-fit writes it for the fitted rows, garrt-predict for
/// any poses.
void write_assignments_csv(const std::filesystem::path& path, const io::PoseTable& table,
                           const std::vector<std::size_t>& rows, const density::Mixture& m,
                           bool log_density = false);

}  // namespace garrt::dpmm
