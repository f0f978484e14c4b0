// relations_error TRAJ.tum RELATIONS [--json]: scores a trajectory with the relations metric of
// Kuemmerle et al. (2009) against a relations file (e.g. ../shared/datasets/intel.relations).
#include <iomanip>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "common/tum.hpp"
#include "tools/relations_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Relations error (Kuemmerle et al. 2009) of a TUM trajectory"};
  std::string traj_path, rel_path;
  bool json = false;
  botlab::RelationsErrorParams params;
  double tol_ms = params.exact_tolerance_us * 1e-3, gap_s = params.max_interpolation_gap_us * 1e-6;
  app.add_option("trajectory", traj_path, "TUM trajectory (timestamp x y z qx qy qz qw)")->required();
  app.add_option("relations", rel_path, "relations file (t1 t2 x y z roll pitch yaw)")->required();
  app.add_flag("--json", json, "print JSON instead of text");
  app.add_option("--exact-tolerance-ms", tol_ms, "a pose this close to a stamp is used as is")
      ->capture_default_str();
  app.add_option("--max-gap-s", gap_s, "otherwise interpolate between poses at most this far apart")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  params.exact_tolerance_us = static_cast<int64_t>(tol_ms * 1e3);
  params.max_interpolation_gap_us = static_cast<int64_t>(gap_s * 1e6);
  try {
    const auto traj = botlab::read_tum(traj_path);
    const auto rels = botlab::read_relations(rel_path);
    const auto r = botlab::relations_error(traj, rels, params);
    if (json) {
      nlohmann::json j = {{"trajectory", traj_path},
                          {"relations", rel_path},
                          {"used", r.used},
                          {"missing", r.missing},
                          {"exact_stamps", r.exact_stamps},
                          {"interpolated_stamps", r.interpolated_stamps},
                          {"trans_mean_m", r.trans_mean_m},
                          {"trans_std_m", r.trans_std_m},
                          {"trans_max_m", r.trans_max_m},
                          {"rot_mean_deg", r.rot_mean_deg},
                          {"rot_std_deg", r.rot_std_deg},
                          {"rot_max_deg", r.rot_max_deg}};
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << std::fixed << std::setprecision(4) << traj_path << " vs " << rel_path << "\n"
                << "  relations used " << r.used << ", missing " << r.missing << " (stamps exact "
                << r.exact_stamps << ", interpolated " << r.interpolated_stamps << ")\n"
                << "  translation: mean " << r.trans_mean_m << " m, std " << r.trans_std_m << " m, max "
                << r.trans_max_m << " m\n"
                << "  rotation:    mean " << r.rot_mean_deg << " deg, std " << r.rot_std_deg << " deg, max "
                << r.rot_max_deg << " deg\n";
    }
    return r.used > 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "relations_error: " << e.what() << "\n";
    return 1;
  }
}
