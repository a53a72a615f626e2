#pragma once
// The fitting options of garrt-fit and garrt-stroke checked with their option names.

#include <algorithm>
#include <cctype>
#include <string>

#include "garrt/dpmm/options.hpp"
#include "garrt/error.hpp"

namespace garrt::tools {

/// FitOptions::validate() with the tools' option names in its messages: "garrt::dpmm::FitOptions:
/// burn_in: ..." is "--burn-in: ..." (each field named as its option, '_' for '-').
inline void validate_fit_options(const dpmm::FitOptions& o) {
  try {
    o.validate();
  } catch (const InvalidArgument& e) {
    std::string m = e.what();
    const std::string prefix = "garrt::dpmm::FitOptions: ";
    if (m.rfind(prefix, 0) == 0) m.erase(0, prefix.size());
    auto part = [&](std::size_t i) { return std::isalnum(static_cast<unsigned char>(m[i])) || m[i] == '_' || m[i] == '-'; };
    for (const std::string field : {"max_iterations", "min_iterations", "iterations", "burn_in", "moves", "mode", "combine",
                                    "singletons", "kappa_prior", "min_weight", "chains", "threads", "auxiliary",
                                    "initial_clusters"}) {
      std::string option = "--" + field;
      std::replace(option.begin(), option.end(), '_', '-');
      for (std::size_t at = m.find(field); at != std::string::npos; at = m.find(field, at)) {
        const std::size_t end = at + field.size();
        if ((at > 0 && part(at - 1)) || (end < m.size() && part(end))) {  // part of a longer word
          at = end;
          continue;
        }
        m.replace(at, field.size(), option);
        at += option.size();
      }
    }
    throw InvalidArgument(m);
  }
}

}  // namespace garrt::tools
