#include "slam/slam_params.hpp"

namespace botlab {

ParamSchema slam_param_schema(SlamParams* p) {
  ParamSchema s;
  s.add_all("mapping", mapping_param_schema(&p->mapping));
  s.add_all("filter", particle_filter_param_schema(&p->pf));
  s.add("scan.max_range_m", &p->scan_import.max_range_m, "longer lidar ranges are no returns, m", positive())
      .add("map.every_n_scans", &p->map_every_n_scans, "publish SLAM_MAP every n-th scan (0: only at the end)",
           non_negative())
      .add("map.block_m", &p->map_block_m, "a growing map grows by whole blocks of this size, m", positive())
      .add("map.publish_cells_per_scan", &p->map_publish_cells_per_scan,
           "a map of N cells is published at most every ceil(N / this) scans (0: no budget)", non_negative())
      .add("particles_every_n_scans", &p->particles_every_n_scans,
           "publish SLAM_PARTICLES every n-th scan (0: never)", non_negative())
      .add("slam.map_min_trans_m", &p->slam_map_min_trans_m, "full SLAM maps a scan after this much motion, m",
           non_negative())
      .add("slam.map_min_rot_rad", &p->slam_map_min_rot_rad, "... or this much rotation, rad", non_negative())
      .add_named("slam.front_end", &p->front_end,
                 "full SLAM's front end: 'filter' (the particle filter) or 'scan_match' (scan matching against a "
                 "local map, with its pose graph, loop closure and the graph: keys)",
                 {{slam_front_end_name(SlamFrontEnd::kFilter), SlamFrontEnd::kFilter},
                  {slam_front_end_name(SlamFrontEnd::kScanMatch), SlamFrontEnd::kScanMatch}})
      .add("slam.ml_estimate", &p->slam_ml_estimate,
           "full SLAM: the estimate is the scan's most likely pose near the filter's")
      .add("slam.ml_min_information_ratio", &p->slam_ml_min_information_ratio,
           "full SLAM: directions the scan fixes less than this share of the best-fixed one follow odometry "
           "(a featureless corridor; 0: never)", between(0.0, 1.0))
      .add("slam.scan_steps", &p->slam_scan_steps,
           "filter front end: the particles move by scan matching's motion against the recent scans (graph: "
           "keys) instead of odometry's")
      .add("loop.enabled", &p->slam_loop_closure, "pose graph with loop closures; the map is rebuilt at the "
           "optimised poses")
      .add("loop.live_correction", &p->slam_loop_live_correction,
           "optimisations move the filter and rebuild the map (else only trajectory_optimized.tum)")
      .add("loop.loosen_snaps", &p->slam_loop_loosen_snaps,
           "filter edges as loose as their disagreement with odometry")
      .add("loop.beam_stride", &p->slam_loop_beam_stride, "matching points: every n-th beam", between(1, 1000))
      .add("loop.edge_sigma_m", &p->slam_loop_match_sigma_xy_m, "consecutive-edge standard deviation, m",
           positive())
      .add("loop.edge_sigma_rad", &p->slam_loop_match_sigma_theta_rad, "consecutive-edge standard deviation, rad",
           positive())
      .add("loop.submap_nodes", &p->slam_loop.submap_nodes, "nodes per submap", between(1, 100000))
      .add("loop.submap_cell_m", &p->slam_loop.submap_grid.meters_per_cell, "submap grid cell, m", positive())
      .add("loop.submap_sigma_m", &p->slam_loop.submap_grid.sigma_m, "submap likelihood width, m", positive())
      .add("loop.sigma_m", &p->slam_loop.loop_sigma_xy_m, "loop-edge standard deviation, m", positive())
      .add("loop.sigma_rad", &p->slam_loop.loop_sigma_theta_rad, "loop-edge standard deviation, rad", positive())
      .add("loop.min_score", &p->slam_loop.loop_min_score, "loop matches are accepted above this score")
      .add("loop.min_slide_drop", &p->slam_loop.loop_min_slide_drop,
           "reject loop matches whose score drops less than this a little off (a corridor)", non_negative())
      .add("loop.window_m", &p->slam_loop.loop_match.window_xy_m, "loop search window, +- m", positive());
  s.add_all("graph", graph_slam_param_schema(&p->graph));  // the scan-matching front end
  return s;
}

const char* slam_mode_name(SlamMode mode) {
  switch (mode) {
    case SlamMode::kMappingOnly: return "mapping-only";
    case SlamMode::kLocalizationOnly: return "localization-only";
    case SlamMode::kFullSlam: return "full SLAM";
  }
  return "?";
}

const char* slam_front_end_name(SlamFrontEnd f) {
  switch (f) {
    case SlamFrontEnd::kFilter: return "filter";
    case SlamFrontEnd::kScanMatch: return "scan_match";
  }
  return "?";
}

}  // namespace botlab
