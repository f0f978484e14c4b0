#include "slam/mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/grid_traversal.hpp"

namespace botlab {

ParamSchema mapping_param_schema(MappingParams* p) {
  ParamSchema s;
  s.add("hit_odds", &p->hit_odds, "log-odds added to a beam's end cell", between(0, 127))
      .add("miss_odds", &p->miss_odds, "log-odds taken from the cells a beam passes", between(0, 127))
      .add("max_range_m", &p->max_range_m, "beams are used up to this range, m", positive())
      .add("ray_stride", &p->ray_stride, "use every n-th beam", between(1, 1000))
      .add("hit_depth_m", &p->hit_depth_m, "the hit is marked this far behind the measured surface, m",
           between(0.0, 1.0))
      .add("clear_no_return", &p->clear_no_return, "clear along the range limit for beams without a return");
  return s;
}

Mapper::Mapper(const MappingParams& params) : params_(params) {}

MappingStats Mapper::update(const LaserScan& scan, const Pose2D& start_pose, const Pose2D& end_pose,
                            OccupancyGrid* grid) {
  MovingScanParams mp;
  mp.beam_stride = params_.ray_stride;
  build_moving_scan(scan, start_pose, end_pose, mp, &rays_);
  return update_rays(rays_, end_pose, grid);
}

MappingStats Mapper::update_rays(const std::vector<ScanRay>& rays, const Pose2D& end_pose, OccupancyGrid* grid) {
  MappingStats st;
  const double max_range = params_.max_range_m;
  if (params_.grow_block_m > 0.0) {
    // The box of everything this scan will touch: the pose, each used beam's origin and its last cell.
    double x0 = end_pose.x, x1 = end_pose.x, y0 = end_pose.y, y1 = end_pose.y;
    for (const ScanRay& r : rays) {
      const WorldRay w = place_ray(r, end_pose);
      const bool hit = w.range > 0.0f && w.range <= max_range;
      if (!hit && !(w.range > 0.0f || params_.clear_no_return)) continue;
      const double len = hit ? static_cast<double>(w.range) + params_.hit_depth_m : max_range;
      const double ex = w.x0 + w.dx * len, ey = w.y0 + w.dy * len;
      x0 = std::min({x0, w.x0, ex});
      x1 = std::max({x1, w.x0, ex});
      y0 = std::min({y0, w.y0, ey});
      y1 = std::max({y1, w.y0, ey});
    }
    const int block = std::max(1, static_cast<int>(std::lround(params_.grow_block_m / grid->meters_per_cell())));
    const bool finite = std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1);
    const auto inside = [&](const GridGeometry& b) {
      return finite && b.num_cells() > 0 && x0 >= b.origin_x && y0 >= b.origin_y && x1 < b.origin_x + b.width_m() &&
             y1 < b.origin_y + b.height_m();
    };
    if (!inside(grid->geometry())) {
      st.grew = finite && grid->grow_to_include(x0, y0, x1, y1, block, params_.max_grid_cells);
      st.growth_refused = !inside(grid->geometry());
    }
  }
  const GridGeometry& g = grid->geometry();
  if (stamps_.size() != grid->num_cells()) {
    stamps_.assign(grid->num_cells(), 0);
    epoch_ = 0;
  }
  if (epoch_ >= std::numeric_limits<uint32_t>::max() / 2 - 1) {  // stamps would wrap: start over
    std::fill(stamps_.begin(), stamps_.end(), 0);
    epoch_ = 0;
  }
  ++epoch_;
  const uint32_t miss_stamp = 2 * epoch_;
  const uint32_t hit_stamp = 2 * epoch_ + 1;
  std::vector<int8_t>& cells = grid->cells();

  const std::size_t n = rays.size();
  origins_.resize(n);
  ends_.resize(n);
  is_hit_.resize(n);

  // Pass 1: the end cells. Hits are applied first so that misses of other beams skip them.
  for (std::size_t i = 0; i < n; ++i) {
    const WorldRay w = place_ray(rays[i], end_pose);
    const bool hit = w.range > 0.0f && w.range <= max_range;
    const double len = hit ? static_cast<double>(w.range) + params_.hit_depth_m : max_range;
    origins_[i] = g.world_to_cell(w.x0, w.y0);
    ends_[i] = g.world_to_cell(w.x0 + w.dx * len, w.y0 + w.dy * len);
    is_hit_[i] = hit ? 1 : (w.range > 0.0f || params_.clear_no_return ? 0 : 2);  // 2 = skipped
    if (is_hit_[i] == 2) continue;
    ++st.beams;
    if (!g.contains(origins_[i])) ++st.origins_outside;
    if (!hit) continue;
    if (!g.contains(ends_[i])) {
      ++st.hits_outside;
      continue;
    }
    const std::size_t k = g.index(ends_[i]);
    if (stamps_[k] != hit_stamp) {
      stamps_[k] = hit_stamp;
      cells[k] = saturating_add(cells[k], params_.hit_odds);
      ++st.hits;
    }
  }

  // Pass 2: the cells each beam passed through (and, for a beam without a hit, its last cell too).
  const int miss = -params_.miss_odds;
  for (std::size_t i = 0; i < n; ++i) {
    if (is_hit_[i] == 2) continue;
    bool entered = false;
    bresenham(origins_[i], ends_[i], is_hit_[i] == 0, [&](int x, int y) {
      if (!g.contains(x, y)) return !entered;  // a straight ray that left the grid never comes back
      entered = true;
      const std::size_t k = g.index(x, y);
      if (stamps_[k] < miss_stamp) {
        stamps_[k] = miss_stamp;
        cells[k] = saturating_add(cells[k], miss);
        ++st.cells_cleared;
      }
      return true;
    });
  }
  return st;
}

}  // namespace botlab
