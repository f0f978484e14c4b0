#pragma once
// SlamSystem's parameters: the modes, the input checks, the map and its publishing, and each mode's
// estimator (slam/mapping_only_estimator.hpp, slam/localizer.hpp, slam/filter_slam.hpp,
// slam/scan_match_estimator.hpp), which read their parts of it.
#include <cstddef>
#include <cstdint>

#include "common/odometry_continuity.hpp"
#include "common/param_schema.hpp"
#include "common/pose.hpp"
#include "common/scan_import.hpp"
#include "common/stream_clock.hpp"
#include "slam/graph_slam.hpp"
#include "slam/loop_closer.hpp"
#include "slam/mapping.hpp"
#include "slam/occupancy_grid.hpp"
#include "slam/particle_filter.hpp"

namespace botlab {

enum class SlamMode { kMappingOnly, kLocalizationOnly, kFullSlam };
const char* slam_mode_name(SlamMode mode);

// Full SLAM's front end: the particle filter on the map being built (botlab's), or graph SLAM's scan
// matching against a rolling local map with its own pose graph and loop closer (slam/scan_match_slam.hpp),
// which holds where odometry is poor and the steps between scans are large.
enum class SlamFrontEnd { kFilter, kScanMatch };
const char* slam_front_end_name(SlamFrontEnd f);

// Full SLAM's loop closer: LoopCloserParams' defaults (graph SLAM's) with smaller submaps, a narrower search,
// loop edges from the nearest node, and sliding matches rejected.
inline LoopCloserParams full_slam_loop_defaults() {
  LoopCloserParams p;
  p.submap_nodes = 20;
  p.loop_match.window_xy_m = 0.5;
  p.loop_match.window_theta_rad = 0.1745;
  p.loop_search_radius_m = 3.0;
  p.link_nearest_node = true;
  p.loop_min_slide_drop = 0.1;
  return p;
}

struct SlamParams {
  SlamMode mode = SlamMode::kMappingOnly;
  MappingParams mapping;
  ScanImportParams scan_import;
  // Scans stamped at once get their beam times spread over the measured interval between consecutive
  // scans (real robots differ: 5 Hz, 13 Hz) when it lies in [min, max]; otherwise over
  // scan_import.scan_period_s. False: always scan_import.scan_period_s.
  bool measure_scan_period = true;
  double min_measured_period_s = 0.02;
  double max_measured_period_s = 0.5;
  // The map grows as the robot goes (mapping-only and full SLAM): it starts as the map_block_m blocks
  // around the first pose (botlab's 10 m x 10 m for a start at the origin) and grows by whole blocks,
  // on a lattice of map_block_m anchored at the world origin, whenever a scan reaches past its edge
  // (slam/mapping.hpp, MappingParams::grow_block_m), up to map_max_cells. map_grows false: the fixed
  // map_geometry (botlab's 10 m x 10 m centred on the origin), clipped at its edge (beams leaving it are
  // counted in SlamStats and reported once). map_geometry.meters_per_cell is the cell size either way.
  // Localization-only uses its map as given.
  bool map_grows = true;
  double map_block_m = 5.0;
  std::size_t map_max_cells = 64000000;
  GridGeometry map_geometry{-5.0, -5.0, 0.05, 200, 200};
  int map_every_n_scans = 1;  // publish SLAM_MAP after every n-th scan (0: only at finish())
  // SLAM_MAP's size budget: a map of N cells is published at most once every ceil(N / budget) scans (and
  // map_every_n_scans), so a map of up to budget cells goes out with every scan and a 100 m x 100 m map
  // (4 million cells at 5 cm, 4 MB) every 20th (2 s at 10 Hz): at most ~budget bytes per scan on LCM.
  // 0: no budget.
  int64_t map_publish_cells_per_scan = 200000;
  bool publish_pose = true;   // emit the pose used for each scan (off when it would echo its own input)
  // A scan is processed once the pose buffer reaches its end time. At its start, and at finish() for
  // the last scans, poses within this margin are extrapolated (clamped); beyond it the scan is dropped.
  int64_t pose_tolerance_us = 250000;
  std::size_t max_pending_scans = 100;  // scans waiting for poses beyond this are dropped, oldest first
  std::size_t pose_buffer_capacity = 20000;
  // The moving laser scan interpolates each beam's pose at a constant rate between the scan's start and
  // end poses; with this on, the heading at each beam's time is taken from the pose stream (odometry, or
  // the pose input of mapping-only) instead, so a turn rate that changes within a scan does not skew it
  // (full SLAM would bake that skew into the map after every turn in place).
  bool deskew_turn_rate_changes = true;
  // ODOMETRY that jumps further between two messages than the robot can move (a driver restart that
  // zeroes it, a reset) is taken as a reset of its frame, not as motion: the step becomes no motion and
  // the stream stays continuous, so the particles are not teleported (common/odometry_continuity.hpp).
  OdometryContinuityParams odometry_continuity;
  // Each input stream's stamps are checked against its recent stamps and the event times they arrived
  // at (common/stream_clock.hpp): a stamp far off is an outlier (counted, never the reference later
  // messages are ordered by); a stream that restarts elsewhere in time is followed after a confirmation.
  StreamClockParams stream_clock;

  // Localization and full SLAM: the particle filter and where it starts.
  ParticleFilterParams pf;
  SlamFrontEnd front_end = SlamFrontEnd::kFilter;
  GraphSlamParams graph;     // full SLAM with the scan-matching front end
  Pose2D initial_pose;       // full SLAM and localization (unless global_init)
  bool global_init = false;  // localization: particles over the map's free space (--global)
  // Localization-only: the fixed map (its geometry replaces map_geometry).
  OccupancyGrid localization_map;
  // Full SLAM: a scan is added to the map only when the estimate moved this far since the last mapped
  // scan (either threshold). Mapping a stationary robot's scans again adds no information but lets
  // one scan's errors saturate the cells.
  double slam_map_min_trans_m = 0.02;
  double slam_map_min_rot_rad = 0.02;
  int particles_every_n_scans = 1;  // publish SLAM_PARTICLES after every n-th scan (0: never)
  // Full SLAM: a beam whose end point, at the predicted pose, falls in unmapped space (an unknown cell
  // with no occupied neighbour) is scored as a no-return. The likelihood field counts unknown space as
  // far from walls, so such beams (new territory ahead) reward any pose that swings them onto walls
  // already mapped; a few of them outweigh the small misfit of all the others, and that pull turns the
  // map a little with every scan while driving into new corridors.
  bool slam_ignore_unmapped_beams = true;
  // Full SLAM: the estimate (what is published and mapped) is the most likely pose of the scan on the map,
  // found by a pattern search on the filter's sensor model from the filter's estimate: steps of
  // slam_ml_step_* halved slam_ml_rounds times (2 cm / 0.01 rad down to 0.6 mm / 0.3 mrad), at most
  // slam_ml_max_moves moves per step size. A climb ending further than slam_ml_max_shift_* from the
  // filter's estimate is discarded. The weighted mean of the particles is biased where the likelihood is
  // lopsided, and full SLAM adds that bias to the map scan after scan (FilterSlam::most_likely_pose).
  bool slam_ml_estimate = true;
  double slam_ml_step_xy_m = 0.02;
  double slam_ml_step_theta_rad = 0.01;
  int slam_ml_rounds = 6;
  int slam_ml_max_moves = 8;
  double slam_ml_max_shift_m = 0.1;
  double slam_ml_max_shift_rad = 0.1;
  // Directions of position the scan does not fix (information below this share of the best-fixed
  // direction's: along a featureless corridor) take odometry's motion instead of the climb's, and the
  // cloud moves with them (0: never). Off by default: it holds the filter in long corridors but, on
  // odometry as poor as the raw Intel log's, loses the track (the figures are in the closing notes).
  double slam_ml_min_information_ratio = 0.0;

  // Full SLAM, filter front end: each scan is also matched against a rolling local map of the recent
  // scans (graph SLAM's front end, slam/graph_slam.hpp, with loop closing off; its `graph:` keys), and the
  // particles move by the matched motion from scan to scan, with the action model's noise, instead of the
  // odometry's (ParticleFilter::predict's second odometry); the rest of the filter keeps the odometry.
  // Odometry that misreads a step by more than the action model's noise (a wheel slip; a noisy
  // odometer or scans far apart, as on building logs) leaves no particle near the truth, and the map
  // built at the filter's estimate is bent for good; the matched motion does not drift with the wheels,
  // and where the matcher finds no match it is the odometry's. Off by default: on the simulated worlds,
  // whose odometry is good, exploration with it scored worse on some seeds, and the matcher costs more
  // than the filter.
  bool slam_scan_steps = false;

  // Full SLAM loop closure (slam/loop_closer.hpp, the back end graph SLAM uses too): a pose-graph node
  // per mapped scan that moved slam_node_min_* by odometry since the last node, at the filter's
  // estimate; consecutive edges from the filter's estimates (when it snaps onto old walls the snap goes into
  // the edge and the loop edges agree with it); loop closures against old submaps. After each
  // optimisation the map is rebuilt from the stored mapped scans at their optimised poses and the
  // particles are moved by the correction of the newest node. The final optimised trajectory is
  // optimized_trajectory(). Off by default: the loop closer's validation keeps look-alike places out of the
  // graph, but the loop edges (submap matches on a 5 cm grid) are still less accurate than the filter's
  // relative poses, and on a long building log the optimisation bends the chain of filter steps to them.
  bool slam_loop_closure = false;
  double slam_node_min_distance_m = 0.2;
  double slam_node_min_angle_rad = 0.0873;  // 5 degrees
  int slam_loop_beam_stride = 2;             // matching points: every n-th beam
  double slam_loop_match_sigma_xy_m = 0.02, slam_loop_match_sigma_theta_rad = 0.01;
  // An edge's standard deviations grow to its disagreement with odometry (the filter's step
  // minus odometry's step), so that a snap onto old walls is a loose edge the loop closures can stretch.
  bool slam_loop_loosen_snaps = true;
  // False: the graph is optimised but the live filter and map are left alone (the optimised poses are
  // only in optimized_trajectory()), which separates the optimisation's accuracy from its feedback.
  bool slam_loop_live_correction = true;
  // The filter drifts less than graph SLAM's front end before it comes back, so the loop search is
  // narrower than graph SLAM's, which keeps look-alike corridors one corridor apart out of the window;
  // smaller submaps (short corridors). Loop matches that slide (a corridor) are rejected.
  LoopCloserParams slam_loop = full_slam_loop_defaults();
};
// The configuration file's keys (slam_main --print-config): mapping, filter, map publishing, full SLAM and
// its loop closure, by name with docs and ranges.
ParamSchema slam_param_schema(SlamParams* p);

}  // namespace botlab
