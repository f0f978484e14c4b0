#pragma once
// Scan-to-map matching. A MatchGrid holds, over a local map, the distance in metres to the nearest
// obstacle (slam/distance_field.hpp) and a likelihood exp(-d^2 / 2 sigma^2) (the likelihood field of
// Probabilistic Robotics 6.4). ScanMatcher::match refines a pose guess in two stages:
//  1. a correlative search (Olson, "Real-time correlative scan matching", ICRA 2009): every candidate
//     of a window in x, y, theta at coarse steps is scored by the sum of the likelihoods at the scan's
//     end points; the points are rotated once per theta (a precomputed table) and shifted by whole
//     cells per x, y, so a candidate costs one table lookup per point and allocates nothing; blocks
//     of candidates are bounded first by a max-pooled copy of the grid and visited best bound first,
//     so blocks that cannot beat the best so far are skipped (branch and bound: the same best as the
//     exhaustive search, ties going to the same candidate);
//  2. a local refinement by Gauss-Newton, point to line (Censi, "An ICP variant using a point-to-line
//     metric", ICRA 2008) with the correspondences looked up in the grid: every obstacle cell keeps the
//     mean of the points that fell in it (sub-cell, not its centre) and the normal of the points of its
//     3 x 3 cells; every cell names its nearest obstacle cell; the refinement minimises
//     sum (n . (T p_i - m))^2 over points within refine_max_distance_m of their m (point to point where
//     the points around m form no line). It used to minimise the bilinear distance field, which is 0 at
//     obstacle cell centres: an interpolated unsigned distance has its minima at the samples, so every
//     wall was pulled to its cells' centres (scan_matcher_test SelfMatchReturnsIdentity: a cloud matched
//     against its own grid came back up to 13 mm and 0.43 mrad off; now < 0.06 mm, 0.003 mrad).
// The score of a pose (ScanMatcher::score_at, ScanMatchResult::score) is the mean of
// MatchGrid::likelihood, by the distance to the surfels (sub-cell); the search's candidates are scored
// by the cells' likelihood (one lookup per point, quantised to the cells).
// Plain library: values in, values out; scratch buffers are reused across calls.
#include <vector>

#include "common/pose.hpp"
#include "slam/moving_laser_scan.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

struct Point2f {
  float x = 0, y = 0;
};

struct MatchGridParams {
  double meters_per_cell = 0.05;
  float sigma_m = 0.1;          // likelihood width: wider gives the coarse search a wider basin
  float max_distance_m = 1.0;   // distances are clamped here (far points carry no information)
  double margin_m = 1.0;        // grid border around the points (from_points)
};

class MatchGrid {
 public:
  MatchGrid() = default;
  // A grid over the bounding box of `points` (+ margin) with each point's cell as an obstacle, its
  // surfel from the points themselves.
  static MatchGrid from_points(const std::vector<Point2f>& points, const MatchGridParams& params = {});
  // A grid over an occupancy grid's cells (log-odds > 0 are obstacles), each obstacle cell one point at
  // its centre (so a thick wall's surface sits half a cell inside its face, as in the distance field).
  static MatchGrid from_grid(const OccupancyGrid& grid, const MatchGridParams& params = {});

  const GridGeometry& geometry() const { return geo_; }
  bool empty() const { return geo_.num_cells() == 0; }
  float likelihood_at_index(std::size_t i) const { return like_[i]; }
  float likelihood_or_zero(int x, int y) const { return geo_.contains(x, y) ? like_[geo_.index(x, y)] : 0.0f; }
  // The largest likelihood_or_zero over the k x k cells from (x, y) up, k = kPoolCells[level]: bounds
  // for the search's branch and bound.
  static constexpr int kPoolCells[2] = {4, 16};
  float pooled_likelihood_or_zero(int level, int x, int y) const {
    const Pool& p = pool_[level];
    const int px = x + kPoolCells[level] - 1, py = y + kPoolCells[level] - 1;
    return px >= 0 && py >= 0 && px < p.width && py < p.height ? p.max[static_cast<std::size_t>(py) * p.width + px]
                                                                : 0.0f;
  }
  // The surface element of an obstacle cell: the mean of its points and, when the points of its 3 x 3
  // cells form a line, that line's unit normal (else line = false: match it point to point).
  struct Surfel {
    float mx = 0, my = 0, nx = 0, ny = 0;
    bool line = false;
  };
  // The surfel of the obstacle cell nearest to the cell containing a world point; nullptr outside the
  // grid or when no obstacle lies within max_distance.
  const Surfel* nearest_surfel(double wx, double wy) const;
  // The likelihood exp(-d^2 / 2 sigma^2) of a world point, d its distance to the nearest surfel (to
  // the surfel's line within half a cell of its mean, or to its mean; sub-cell, unlike the cells'
  // likelihood_or_zero); 0 outside the grid or beyond max_distance.
  float likelihood(double wx, double wy) const;
  float max_distance() const { return max_distance_; }

 private:
  // Per cell with points: count, sum x, sum y, sum xx, sum xy, sum yy of its points.
  struct CellMoments {
    double m[6] = {0, 0, 0, 0, 0, 0};
  };
  // `slot` per cell: its entry in `sums`, -1 for a cell without points (free).
  void build(const OccupancyGrid& occ, const std::vector<int>& slot, const std::vector<CellMoments>& sums,
             const MatchGridParams& params);
  void build_pools();
  GridGeometry geo_;
  std::vector<float> like_;
  // pooled_likelihood_or_zero for window corners from (-k + 1, -k + 1) to the far corner, row by row.
  struct Pool {
    std::vector<float> max;
    int width = 0, height = 0;
  };
  Pool pool_[2];
  std::vector<Surfel> surfels_;
  std::vector<int> nearest_;  // per cell, the index in surfels_ of the nearest obstacle cell, -1 none
  float max_distance_ = 1.0f;
  float inv_two_sigma2_ = 50.0f;
};

struct ScanMatchParams {
  double window_xy_m = 0.3;               // search +- this in x and y around the guess
  double window_theta_rad = 0.1396;       // +- 8 degrees
  int xy_step_cells = 1;                  // search step in x, y (grid cells)
  double theta_step_rad = 0.01745;        // 1 degree
  bool refine = true;                     // Gauss-Newton after the search
  int refine_iterations = 20;
  double refine_max_distance_m = 0.3;     // points further from an obstacle are outliers in refinement
  // Refinement may not move the pose further than this from the search's best (else it is rejected).
  double refine_max_shift_m = 0.2;
  // Optional motion prior for the search (Olson 2009: posterior = scan likelihood x motion prior): each
  // candidate's score is multiplied by exp(-dxy^2 / 2 sxy^2 - dtheta^2 / 2 stheta^2), its offset from
  // the guess, so that of two look-alike places (a corridor, a junction turned by 90 degrees) the one
  // nearer the odometry wins. 0 (default): no prior.
  double prior_sigma_xy_m = 0.0;
  double prior_sigma_theta_rad = 0.0;
};

struct ScanMatchResult {
  Pose2D pose;
  double score = 0;         // mean likelihood of the points at `pose` (MatchGrid::likelihood), in [0, 1]
  double search_score = 0;  // the same at the search's best candidate
  int points = 0;
};

// End points of the rays with a return within [min_range, max_range], in the scan's end-pose frame,
// every `stride`-th ray. `out` is cleared first.
void scan_end_points(const std::vector<ScanRay>& rays, float min_range_m, float max_range_m, int stride,
                     std::vector<Point2f>* out);

class ScanMatcher {
 public:
  explicit ScanMatcher(const ScanMatchParams& params = {}) : params_(params) {}
  // Matches points (robot frame) against the grid starting from `guess` (grid frame).
  ScanMatchResult match(const std::vector<Point2f>& points, const Pose2D& guess, const MatchGrid& grid);
  // The prior factor of a pose offset (1 without a prior).
  double prior_factor(const Pose2D& pose, const Pose2D& guess) const;
  // The mean likelihood of the points at a pose.
  static double score_at(const std::vector<Point2f>& points, const Pose2D& pose, const MatchGrid& grid);
  // Gauss-Newton refinement alone, from `start`.
  Pose2D refine(const std::vector<Point2f>& points, const Pose2D& start, const MatchGrid& grid) const;

  const ScanMatchParams& params() const { return params_; }
  ScanMatchParams& mutable_params() { return params_; }

 private:
  ScanMatchParams params_;
  std::vector<float> rotated_;   // scratch: per theta, the rotated points in grid-cell units
  std::vector<int> cells_;       // scratch: per theta and point, the flat cell offset at the centre shift
  std::vector<double> prior_xy_, prior_theta_;  // scratch: separable prior factors per shift and theta
  struct Block {
    double bound;     // no candidate of the block scores above this
    int t, ix0, iy0;  // its theta and first x, y shift (search steps)
  };
  // The bound of the block of `size` x `size` shifts from (ix0, iy0) at theta t, by pool `level`.
  Block bound_block(const MatchGrid& grid, int level, int t, int ix0, int iy0, int size, int nxy, int nth,
                    int step, std::size_t np) const;
  std::vector<Block> blocks_, sub_blocks_;  // scratch
};

}  // namespace botlab
