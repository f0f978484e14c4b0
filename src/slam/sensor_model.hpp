#pragma once
// The likelihood-field range finder model (Probabilistic Robotics 6.4, table 6.3,
// likelihood_field_range_finder_model). Each beam endpoint is scored by its distance d to the nearest
// obstacle of the map:
//   p(z_k | x, m) = z_hit * N(d; 0, sigma_hit^2) + z_rand / z_max_range        (beams with a return)
//   p(z_k | x, m) = z_max                                                       (no return: a constant)
// and a scan by the SUM of log p over its beams (the product of PR's algorithm in the log domain, so
// weights never underflow).
//
// Where the surface is: an occupied cell is a square, and a beam ends on its face, not at its centre.
// The table holds, per cell, the SIGNED distance from the cell centre to the nearest obstacle face:
// outside, the distance field to the nearest occupied centre minus half a cell; inside an obstacle,
// minus (the distance to the nearest free centre minus half a cell). Bilinear interpolation between
// centres is then 0 exactly on the faces, and a beam is scored by |d|: an end point behind the
// surface (inside the wall) is as wrong as one the same distance in front of it (behind_weight).
// Without the faces the optimum of the field is biased by up to half a cell. Without the inside half
// (negative distances scored as 0) the response is one-sided: every end point anywhere inside a wall
// scores as a perfect hit, so the likelihood has a flat top as wide as the mapped wall is thick, poses
// slide toward walls at no cost, and full SLAM, which maps each scan at its estimate, thickens the walls
// it slid into and widens the plateau further (PR 6.4's field assumes end points outside obstacles).
//
// Speed: the distance field (slam/distance_field.hpp, exact Euclidean transform) is turned into a flat
// table once per map change, so a beam costs one rigid transform, one bilinear lookup and one lookup
// of log p by distance in a fine 1-D table (no exp or log per beam). The beams of a scan are built once per scan by THE moving laser scan
// (slam/moving_laser_scan.hpp): each beam from its own interpolated origin, expressed in the frame of
// the robot at the end of the scan, so each particle applies its pose as one rigid transform. Nothing is
// allocated per particle or per beam.
//
// Maps that change (SLAM): update_map() compares the obstacle cells with those of the last map and
// recomputes the table only inside a window around the cells that changed (exact, because distances
// are clamped at max_distance_m), or not at all when no obstacle cell changed.
#include <cstdint>
#include <vector>

#include "common/param_schema.hpp"
#include "common/laser_scan.hpp"
#include "common/pose.hpp"
#include "slam/moving_laser_scan.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

struct SensorModelParams {
  // Mixture weights (PR 6.3/6.4); z_hit + z_rand + z_max = 1.
  double z_hit = 0.9;
  double z_rand = 0.08;
  double z_max = 0.02;
  // Spread of the hit component (PR 6.4's sigma_hit): the map's cell size plus the lidar's range noise.
  double sigma_hit_m = 0.05;
  // The lidar's maximum range (RPLidar A1: 12 m): random readings are uniform over [0, max_range_m].
  double max_range_m = 12.0;
  // Distances beyond this score like a random reading only; it also bounds the window recomputed
  // when the map changes. 10 sigma_hit is far in the tail of the Gaussian.
  double max_distance_m = 0.5;
  // Score every n-th beam: the cost per particle is linear in the beams scored.
  int beam_stride = 1;
  // Bilinear interpolation of the table between cell centres: sub-cell accuracy on a 5 cm grid.
  bool bilinear = true;
  // The distance field measures to obstacle cell CENTRES; distances are reduced by this many cells so
  // they measure to the cells' faces (0.5 = half a cell, the face of a square cell; 0 = centres).
  // Inside obstacles the signed distance is measured to the same surface.
  double surface_offset_cells = 0.5;
  // An end point behind the surface (inside an obstacle) scores as one in front of it at this many times
  // its depth: 1 = the symmetric field, 0 = the one-sided field (anywhere inside a wall is a perfect hit).
  // 1 because any pull toward walls is compounded by full SLAM, which maps each scan at its estimate. A
  // lidar that reads near walls long (the real Mbot's) wants a smaller weight, tolerant of end points
  // inside walls; the figures for both are in docs/results.md.
  double behind_weight = 1.0;
  // A map cell is an obstacle when its log-odds is above this (botlab: > 0).
  int occupied_threshold = 0;
};
// The likelihood field's parameters by name, with their docs and ranges.
ParamSchema sensor_model_param_schema(SensorModelParams* p);

class SensorModel {
 public:
  explicit SensorModel(const SensorModelParams& params = {});

  // Recomputes the whole table from a map.
  void set_map(const OccupancyGrid& map);
  // Brings the table up to date with a changed map: only the window around the obstacle cells that
  // changed since the last map is recomputed (the whole table when the geometry changed or when the
  // window would cover most of the map). Returns whether anything was recomputed.
  bool update_map(const OccupancyGrid& map);
  bool has_map() const { return !table_.empty(); }
  bool map_has_obstacles() const { return num_obstacles_ > 0; }
  const GridGeometry& geometry() const { return geometry_; }

  // Once per scan: the beams from the robot's poses (any common frame, e.g. odometry) at the scan's
  // start and end times, in the end-pose frame (THE moving laser scan).
  void prepare_scan(const LaserScan& scan, const Pose2D& start_pose, const Pose2D& end_pose);
  // Per particle: sum over the prepared beams of log p(z_k | x, m), x = the robot at the scan's end.
  double log_likelihood(const Pose2D& end_pose) const;
  // Beams used for the last prepared scan: with a return, and without one.
  int num_hit_beams() const { return static_cast<int>(end_x_.size()); }
  int num_no_return_beams() const { return num_no_return_; }

  // The per-beam model at a distance d (metres) from the nearest obstacle, log p.
  double log_p_at_distance(double d) const;
  // At cell (x, y) of the map: the signed distance (cells) from its centre to the nearest obstacle face
  // (negative inside obstacles), and log p of a beam ending at its centre (by the absolute distance).
  float distance_cells_at(int x, int y) const { return table_[padded_index(x, y)]; }
  float table_at(int x, int y) const { return log_p_of_cells(table_[padded_index(x, y)]); }
  const SensorModelParams& params() const { return params_; }

 private:
  std::size_t padded_index(int x, int y) const {
    return static_cast<std::size_t>(y + kPad) * padded_width_ + static_cast<std::size_t>(x + kPad);
  }
  void allocate(const GridGeometry& g);
  // Recomputes the table for the cells of [x0, x1) x [y0, y1) from the obstacles of `map`.
  void compute_window(const OccupancyGrid& map, int x0, int y0, int x1, int y1);
  bool is_obstacle(int8_t v) const { return v > params_.occupied_threshold; }
  float log_p_of_cells(float d) const {
    const float j = (d >= 0.0f ? d : -behind_weight_ * d) * kBinsPerCell + 0.5f;  // behind a face, in front
    return j < static_cast<float>(max_bin_) ? log_p_by_bin_[static_cast<std::size_t>(j)] : far_log_p_;
  }

  static constexpr int kPad = 1;  // a border of "far" cells so bilinear lookups need one bounds test
  static constexpr float kBinsPerCell = 32.0f;  // resolution of log p by distance (1.6 mm at 5 cm)
  SensorModelParams params_;
  float behind_weight_ = 1.0f;
  GridGeometry geometry_;
  int padded_width_ = 0, padded_height_ = 0;
  std::vector<float> table_;             // signed distance to the nearest obstacle face per cell (cells), padded
  std::vector<float> log_p_by_bin_;      // log p at distance j / kBinsPerCell cells
  int max_bin_ = 0;                      // log_p_by_bin_.size() - 1: max_distance_m and beyond
  float far_cells_ = 0.0f;               // max_distance_m in cells
  std::vector<uint8_t> obstacle_;        // obstacle mask of the last map (change detection)
  std::size_t num_obstacles_ = 0;
  float far_log_p_ = 0.0f;               // log p beyond max_distance_m (or off the map)
  float no_return_log_p_ = 0.0f;
  // The prepared scan: beam endpoints in the end-pose frame, in metres.
  std::vector<ScanRay> rays_;
  std::vector<float> end_x_, end_y_;
  int num_no_return_ = 0;
};

}  // namespace botlab
