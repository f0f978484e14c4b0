#pragma once
// A* on the occupancy grid (Hart, Nilsson and Raphael 1968), 8-connected, with the octile heuristic.
//
// Rules (the same in the Dijkstra reference of the tests):
// - A cell is traversable when it is not an obstacle (occupied; unknown too when unknown_is_blocked) and
//   its distance to the nearest obstacle cell centre is more than robot_radius_m (obstacle_distance_grid.hpp,
//   is_clear). Cells closer than the radius are never entered.
// - A diagonal move is allowed only when both cells it passes between (the two orthogonal neighbours)
//   are traversable: no cutting of blocked corners, and the straight segment between the two cell centres
//   stays in traversable cells (it only touches the corner cells at their common corner).
// - The cost of moving from cell a to a neighbour b is
//       c(a, b) = |ab| * (1 + w * p(d_b)),   p(d) = ((D - d) / (D - r))^e  for r < d < D, else 0,
//   with |ab| the step length in metres (res or res * sqrt(2)), d_b the obstacle distance of b, r the robot
//   radius, D = obstacle_cost_distance_m, w = obstacle_cost_weight and e = obstacle_cost_exponent. The
//   penalty p falls from 1 at the radius to 0 at D, so paths keep away from walls when there is room.
//   c(a, b) >= |ab|, so the octile distance is an admissible and consistent heuristic and the path is
//   optimal for this cost; with w = 0 it is the shortest 8-connected path.
//
// Speed: per map, the planner builds a flat table of step-cost factors (0 = may not enter) and labels
// the connected regions of traversable cells, so a goal in another region is answered "no path" without
// a search. Per query it uses an indexed binary heap (decrease-key in place, every cell pushed and
// popped at most once) and per-cell search records kept between queries and reset by a search stamp:
// no allocation per expanded node and no clearing of whole arrays.
#include <cstdint>
#include <string>
#include <vector>

#include "common/grid_geometry.hpp"
#include "common/param_schema.hpp"
#include "planning/obstacle_distance_grid.hpp"
#include "planning/robot_radius.hpp"
#include "slam/occupancy_grid.hpp"

namespace botlab {

struct AStarParams {
  double robot_radius_m = kRobotRadiusM;  // cells at most this far from an obstacle are never entered
  double obstacle_cost_distance_m = 0.3;  // D: cells nearer than this to an obstacle cost extra
  double obstacle_cost_weight = 1.0;      // w: extra cost at the radius, as a share of the step length; 0 = off
  double obstacle_cost_exponent = 2.0;    // e: shape of the penalty between the radius and D
  bool unknown_is_blocked = true;         // botlab: unknown cells (log-odds 0) are obstacles
  int occupied_threshold = 0;             // a cell is occupied when its log-odds is above this
  // Drift can put the start estimate inside an obstacle's margin: when true, plan from the nearest
  // traversable cell within start_recovery_radius_m instead of failing (PlanResult::start_recovered).
  bool recover_start = false;
  double start_recovery_radius_m = 0.3;
};
// Every field by name with its doc and valid range (the planner's configuration file).
ParamSchema astar_param_schema(AStarParams* p);

enum class PlanStatus {
  kFound,
  kNoMap,                 // no map given yet, or a map with no cells
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartInObstacle,
  kGoalInObstacle,
  kStartInUnknown,        // only when unknown_is_blocked
  kGoalInUnknown,
  kStartTooCloseToObstacle,
  kGoalTooCloseToObstacle,
  kNoPath,                // start and goal are valid but not connected
};
const char* to_string(PlanStatus s);

struct PlanResult {
  PlanStatus status = PlanStatus::kNoMap;
  std::string message;            // human-readable reason (names the point, the cell and the distance)
  std::vector<CellIndex> cells;   // the A* path, start cell first, goal cell last (empty when not found)
  double grid_length_m = 0.0;     // length of the cell path (cell centre to cell centre)
  double cost = 0.0;              // its cost, as defined above
  bool start_recovered = false;   // planned from start_cell, the nearest safe cell to the given start
  CellIndex start_cell;
  CellIndex goal_cell;
  std::size_t expansions = 0;     // nodes taken off the heap
  bool found() const { return status == PlanStatus::kFound; }
};

class AStarPlanner {
 public:
  explicit AStarPlanner(const AStarParams& params = {});

  // New parameters apply at once (to the last map too).
  void set_params(const AStarParams& params);
  const AStarParams& params() const { return params_; }
  const OccupancyGrid& map() const { return grid_; }
  // Takes a map. The obstacle distances are recomputed only when its obstacles changed, the cost table
  // only when the distances or the parameters changed. Returns true when the distances were recomputed.
  bool set_map(const OccupancyGrid& grid);
  bool has_map() const { return !cell_kind_.empty(); }
  const ObstacleDistanceGrid& distances() const { return distances_; }
  const GridGeometry& geometry() const { return distances_.geometry(); }

  // Plans from the world point (sx, sy) to (gx, gy). Reuses out's buffers.
  void plan(double sx, double sy, double gx, double gy, PlanResult* out);
  PlanResult plan(double sx, double sy, double gx, double gy);

  // True when the robot may stand on cell (x, y) (inside the map, see the rules above).
  bool traversable(int x, int y) const {
    return distances_.geometry().contains(x, y) && step_factor_[distances_.geometry().index(x, y)] > 0.0f;
  }

 private:
  enum CellKind : uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };
  struct HeapEntry {
    double f;       // g + h
    float g;        // for breaking ties of f only (towards the goal), so float precision is enough
    int32_t index;
  };

  void rebuild_cost_table();
  void label_components();
  // Checks an endpoint; returns kFound when it may be planned from/to.
  PlanStatus check_endpoint(double wx, double wy, bool is_start, CellIndex* cell, std::string* why) const;
  bool recover(double wx, double wy, CellIndex* cell) const;
  void search(CellIndex start, CellIndex goal, PlanResult* out);
  double heuristic(int x, int y, int gx, int gy) const;

  AStarParams params_;
  OccupancyGrid grid_;  // the last map, kept so that new parameters can be applied to it
  ObstacleDistanceGrid distances_;
  std::vector<uint8_t> cell_kind_;
  // Per cell: the factor (1 + w p(d)) of the cost to enter it, or 0 when it may not be entered.
  std::vector<float> step_factor_;
  // Per cell: the connected region of traversable cells it belongs to (same move rules), -1 = blocked.
  // A goal in another region than the start has no path: answered without a search.
  std::vector<int32_t> component_;
  uint64_t table_version_ = 0;
  bool table_valid_ = false;

  // Search buffers, reused: one record per cell (one cache line touched per visit), valid when its
  // stamp equals stamp_; heap_pos < 0 means closed. The heap is an indexed binary heap (decrease-key
  // in place, so every cell is pushed and popped at most once).
  struct Node {
    double g;
    int32_t parent;
    int32_t heap_pos;
    uint32_t stamp;
  };
  static constexpr int32_t kClosed = -1;
  std::vector<Node> nodes_;
  std::vector<HeapEntry> heap_;
  uint32_t stamp_ = 0;
  void heap_sift_up(std::size_t i);
  void heap_pop();

  // The 8 neighbours: offsets in x, y and in the flat index, and step lengths in metres.
  int dx_[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  int dy_[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  int32_t offset_[8] = {};
  double step_m_[8] = {};
};

}  // namespace botlab
