#pragma once
// The Challenge's criteria of one exploration run as text and JSON (explore_bench, explore_score).
#include <string>

#include <nlohmann/json.hpp>

#include "explore/explore_loop.hpp"

namespace botlab {

// The Challenge's targets: COMPLETE, coverage >= 95 %, correlation >= 0.85, no collision, within 5 cm of home.
struct ExploreTargets {
  double min_coverage = 0.95;
  double min_correlation = 0.85;
  int max_collisions = 0;
  double max_final_distance_m = 0.05;
};

bool meets_targets(const ExploreResult& r, const ExploreTargets& t = {});
nlohmann::json result_to_json(const ExploreResult& r, const ExploreTargets& t = {});
std::string result_to_text(const std::string& name, const ExploreResult& r, const ExploreTargets& t = {});

}  // namespace botlab
