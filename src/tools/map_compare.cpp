// map_compare BUILT.map TRUTH.map [--json] [--start X Y]: how well a built map matches a reference
// (docs/design.md section 7): map correlation over the cells known in both, coverage of the truth's free
// space reachable from the start, and the share of commonly known cells on which they disagree.
// Maps on different grids are compared in world coordinates (each truth cell against the built map's
// cell containing its centre).
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "slam/map_file.hpp"
#include "slam/map_metrics.hpp"

using namespace botlab;

int main(int argc, char** argv) {
  CLI::App app{"map_compare: correlation, coverage and disagreement of a built map against a reference map"};
  std::string built_path, truth_path;
  bool json = false;
  std::vector<double> start{0.0, 0.0};
  MapCompareParams params;
  app.add_option("BUILT", built_path, "the map to evaluate (.map)")->required();
  app.add_option("TRUTH", truth_path, "the reference map (.map)")->required();
  app.add_flag("--json", json, "print JSON instead of text");
  app.add_option("--start", start, "where the robot started (x y, metres): seed of the reachable free space")
      ->expected(2)->capture_default_str();
  app.add_option("--start-radius", params.start_search_radius_m,
                 "if the start is not free in TRUTH, the nearest free cell within this radius is used")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  params.start_x = start[0];
  params.start_y = start[1];

  OccupancyGrid built, truth;
  try {
    built = load_map(built_path);
    truth = load_map(truth_path);
  } catch (const std::exception& e) {  // MapFileError; std::bad_alloc on a machine short of memory
    std::cerr << "map_compare: " << e.what() << "\n";
    return 1;
  }
  const MapComparison c = compare_maps(built, truth, params);
  if (json) {
    nlohmann::json j{{"built", built_path},
                     {"truth", truth_path},
                     {"correlation", c.correlation},
                     {"known_in_both", c.known_in_both},
                     {"disagreeing", c.disagreeing},
                     {"disagreement_share", c.disagreement_share},
                     {"coverage", c.coverage},
                     {"reachable_free", c.reachable_free},
                     {"reachable_known_free", c.reachable_known_free},
                     {"start", {params.start_x, params.start_y}},
                     {"start_found", c.start_found}};
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("correlation         %.4f  (over %lld cells known in both maps)\n", c.correlation,
                static_cast<long long>(c.known_in_both));
    std::printf("coverage            %.4f  (%lld of %lld free truth cells reachable from (%.2f, %.2f))\n", c.coverage,
                static_cast<long long>(c.reachable_known_free), static_cast<long long>(c.reachable_free),
                params.start_x, params.start_y);
    std::printf("disagreement share  %.4f  (%lld cells occupied in one map, free in the other)\n",
                c.disagreement_share, static_cast<long long>(c.disagreeing));
    if (!c.start_found) std::printf("warning: no free truth cell near the start: coverage is 0\n");
  }
  return 0;
}
