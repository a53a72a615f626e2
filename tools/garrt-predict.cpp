// garrt-predict — membership probabilities and log-density of NEW poses under a fitted density.

#include <iostream>
#include <numeric>
#include <string>
#include <vector>

#include "garrt/density/density_json.hpp"
#include "garrt/dpmm/fit_io.hpp"
#include "garrt/io/pose_csv.hpp"
#include "tool_common.hpp"

int main(int argc, char** argv) {
  std::string density, poses, output;
  bool quiet = false;
  CLI::App app{"Score poses under a grasp-affordance density: for every row of a pose CSV, the most probable\n"
               "component, the membership probabilities and the log-density (the predict / predict_proba /\n"
               "score_samples of the Python GraspDensity).",
               "garrt-predict"};
  app.add_option("density", density, "density JSON (garrt-fit output or a spec)")->required();
  app.add_option("poses", poses, "pose CSV: x,y,z,qw,qx,qy,qz[,...] in the density's units and frame")->required();
  app.add_option("-o,--output", output, "CSV: input columns, cluster, p0..p{K-1}, log_density")->required();
  app.add_flag("-q,--quiet", quiet, "print nothing but errors");
  app.footer("Example:\n  garrt-predict density.json new_poses.csv -o scored.csv\n"
             "Exit status: 0 success, 2 bad usage or bad input, 1 another failure.");
  if (const int code = garrt::tools::parse(app, argc, argv); code >= 0) return code;

  return garrt::tools::run("garrt-predict", [&] {
    garrt::tools::check_outputs(app, {{"-o", output}}, {{"input density file", density}, {"input poses file", poses}});
    const auto doc = garrt::tools::read_input([&] { return garrt::density::read_density(density); });
    const auto table = garrt::tools::read_input([&] { return garrt::io::read_pose_csv(poses); });
    for (const std::string& name : table.extra_names) {
      const bool p_digits = name.size() > 1 && name[0] == 'p' &&
                            name.find_first_not_of("0123456789", 1) == std::string::npos;
      if (name == "cluster" || name == "log_density" || p_digits)
        throw garrt::ParseError(poses + ": column '" + name + "': the output adds a column of this name; rename it");
    }
    std::vector<std::size_t> rows(table.size());
    std::iota(rows.begin(), rows.end(), std::size_t{0});
    try {
      garrt::dpmm::write_assignments_csv(output, table, rows, doc.mixture, true);
    } catch (const garrt::InvalidArgument& e) {  // a pose no component can weigh: "line N: ..."
      throw garrt::InvalidArgument(poses + ": " + e.what());
    }
    if (!quiet)
      std::cerr << "garrt-predict: " << rows.size() << " poses scored under " << doc.mixture.size()
                << " components of " << density << " -> " << output << '\n';
    return garrt::tools::kExitOk;
  });
}
