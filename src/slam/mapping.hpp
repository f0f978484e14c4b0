#pragma once
// Occupancy-grid mapping (Probabilistic Robotics, Table 9.1, with the inverse sensor model of
// Table 9.2 reduced to integer log-odds steps): for every beam of a scan, cast from the beam's own
// origin (the moving laser scan, slam/moving_laser_scan.hpp) to its end with integer Bresenham
// stepping; the cells passed through lose `miss_odds`, the end cell gains `hit_odds`, saturating at
// [-127, 127]. A beam longer than max_range_m clears along max_range_m and marks nothing; a beam
// with no return does the same when clear_no_return is set. Within one scan each cell is updated at
// most once, and a hit wins over a miss (as Cartographer's range data inserter does): several beams
// ending in or grazing the same cell count once, so the result does not depend on the beam density
// near the robot.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/laser_scan.hpp"
#include "common/param_schema.hpp"
#include "common/pose.hpp"
#include "slam/moving_laser_scan.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

struct MappingParams {
  // Log-odds steps. botlab used kHitOdds = 3, kMissOdds = 1; we keep the hit at 3 and take 2 per
  // miss: a cell must be passed more than 1.5 times as often as it is hit to turn free. Range noise
  // scatters a wall's end points over the cells around it; with 3:1 a cell in front of the wall hit by
  // a quarter of the beams stays occupied and walls come out two cells thick, which 3:2 avoids. Free
  // space saturates after ~64 scans; a wall cell is confidently occupied after a few scans.
  int hit_odds = 3;
  int miss_odds = 2;
  // Beams are used up to this range (botlab's 5 m). Longer beams clear along this length only: their
  // end points are the least accurate (angle error grows with range) and the arena is 10 m across.
  float max_range_m = 5.0f;
  // The obstacle lies behind the surface a beam measured (PR Table 9.2's inverse sensor model with
  // the occupied region [z, z + alpha] rather than centred on z): the hit is marked at range +
  // hit_depth_m. Half a 5 cm cell: where a wall's surface lies on a cell boundary, range noise would
  // otherwise split the end points between the wall cell and the free cell in front of it.
  float hit_depth_m = 0.025f;
  // No-return beams (range 0): true clears along max_range_m. Off by default: real and simulated
  // lidars drop returns on walls too (dark or glancing surfaces, ~2% of beams), and clearing through
  // them erases walls and the insides of boxes over a long run.
  bool clear_no_return = false;
  int ray_stride = 1;  // use every n-th beam (1 = all)
  // > 0: the grid grows (OccupancyGrid::grow_to_include) by whole blocks of this many metres when a scan's
  // beams (their origins, and their ends as marked or cleared) or the robot's pose fall outside it;
  // 0: the grid is clipped at its edge. Growth stops at max_grid_cells (beyond it the grid clips).
  double grow_block_m = 0.0;
  std::size_t max_grid_cells = 64000000;  // 400 m x 400 m at 5 cm: 64 MB of cells
};
// Every field a configuration file sets, by name, with its doc and range.
ParamSchema mapping_param_schema(MappingParams* p);

struct MappingStats {
  int beams = 0;             // beams used (after the stride)
  int hits = 0;              // end cells marked occupied
  int hits_outside = 0;      // end points outside the grid (clipped, not marked)
  int origins_outside = 0;   // beams whose origin lies outside the grid
  int cells_cleared = 0;     // cells that lost miss_odds
  bool grew = false;         // the grid grew to hold this scan (its geometry changed)
  bool growth_refused = false;  // it would have grown beyond max_grid_cells (or the scan is not finite)
};

class Mapper {
 public:
  explicit Mapper(const MappingParams& params = {});

  // Adds one scan to the grid. start_pose / end_pose: the robot at scan.start_utime() and
  // scan.end_utime(), in the grid's frame. With grow_block_m the grid grows to hold the scan first;
  // otherwise it is clipped: beams leaving it are cut at its edge and counted in the returned stats.
  MappingStats update(const LaserScan& scan, const Pose2D& start_pose, const Pose2D& end_pose,
                      OccupancyGrid* grid);
  // The same from rays already built (in end_pose's frame), for callers that have them.
  MappingStats update_rays(const std::vector<ScanRay>& rays, const Pose2D& end_pose, OccupancyGrid* grid);

  const MappingParams& params() const { return params_; }

 private:
  MappingParams params_;
  std::vector<ScanRay> rays_;      // scratch, capacity reused across scans
  std::vector<CellIndex> ends_;    // scratch: per ray, its origin and end cells
  std::vector<CellIndex> origins_;
  std::vector<uint8_t> is_hit_;
  // Per cell, the scan stamp of its last update: 2 * epoch for a miss, 2 * epoch + 1 for a hit. A cell
  // whose stamp is >= 2 * epoch was already updated in this scan. No clearing between scans.
  std::vector<uint32_t> stamps_;
  uint32_t epoch_ = 0;
};

}  // namespace botlab
