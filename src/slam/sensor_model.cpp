#include "slam/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "slam/distance_field.hpp"

namespace botlab {

ParamSchema sensor_model_param_schema(SensorModelParams* p) {
  ParamSchema s;
  s.add("z_hit", &p->z_hit, "weight of the hit Gaussian (PR 6.4)", between(0.0, 1.0))
      .add("z_rand", &p->z_rand, "weight of random readings", between(0.0, 1.0))
      .add("z_max", &p->z_max, "weight of no-return readings", between(0.0, 1.0))
      .add("sigma_hit_m", &p->sigma_hit_m, "spread of the hit Gaussian, m", positive())
      .add("behind_weight", &p->behind_weight,
           "an end point behind a wall's face scores as this many times its depth in front (1: symmetric)",
           non_negative())
      .add("beam_stride", &p->beam_stride, "score every n-th beam", between(1, 1000));
  return s;
}

SensorModel::SensorModel(const SensorModelParams& params) : params_(params) {
  if (!(params_.behind_weight >= 0.0))
    throw std::invalid_argument("sensor model: behind_weight must be >= 0 (got " +
                                std::to_string(params_.behind_weight) + ")");
  behind_weight_ = static_cast<float>(params_.behind_weight);
  far_log_p_ = static_cast<float>(log_p_at_distance(params_.max_distance_m));
  no_return_log_p_ = params_.z_max > 0.0 ? static_cast<float>(std::log(params_.z_max)) : 0.0f;
}

double SensorModel::log_p_at_distance(double d) const {
  // PR table 6.3: q *= z_hit * prob(dist, sigma_hit) + z_random / z_max.
  d = std::min(d, params_.max_distance_m);
  const double s = params_.sigma_hit_m;
  const double hit = params_.z_hit * std::exp(-0.5 * d * d / (s * s)) / (std::sqrt(2.0 * kPi) * s);
  return std::log(hit + params_.z_rand / params_.max_range_m);
}

void SensorModel::allocate(const GridGeometry& g) {
  geometry_ = g;
  padded_width_ = g.width + 2 * kPad;
  padded_height_ = g.height + 2 * kPad;
  far_cells_ = static_cast<float>(params_.max_distance_m / g.meters_per_cell);
  table_.assign(static_cast<std::size_t>(padded_width_) * padded_height_, far_cells_);
  obstacle_.assign(g.num_cells(), 0);
  num_obstacles_ = 0;
  // log p by distance, finely binned: the per-beam cost is a lookup, not an exp and a log.
  max_bin_ = static_cast<int>(std::ceil(far_cells_ * kBinsPerCell));
  log_p_by_bin_.resize(static_cast<std::size_t>(max_bin_) + 1);
  for (int j = 0; j <= max_bin_; ++j)
    log_p_by_bin_[j] = static_cast<float>(log_p_at_distance(j / kBinsPerCell * g.meters_per_cell));
}

void SensorModel::set_map(const OccupancyGrid& map) {
  allocate(map.geometry());
  compute_window(map, 0, 0, map.width(), map.height());
}

void SensorModel::compute_window(const OccupancyGrid& map, int x0, int y0, int x1, int y1) {
  const GridGeometry& g = map.geometry();
  // Distances inside the window are clamped at max_distance, so they depend only on obstacles within
  // max_distance of it: the transform runs on the window grown by that margin.
  const int margin = static_cast<int>(std::ceil(params_.max_distance_m / g.meters_per_cell)) + 1;
  const int ox0 = std::max(0, x0 - margin), oy0 = std::max(0, y0 - margin);
  const int ox1 = std::min(g.width, x1 + margin), oy1 = std::min(g.height, y1 + margin);
  GridGeometry sub_geometry = g;
  sub_geometry.origin_x = g.origin_x + ox0 * g.meters_per_cell;
  sub_geometry.origin_y = g.origin_y + oy0 * g.meters_per_cell;
  sub_geometry.width = ox1 - ox0;
  sub_geometry.height = oy1 - oy0;
  OccupancyGrid sub(sub_geometry);
  for (int y = oy0; y < oy1; ++y)
    std::copy_n(map.cells().data() + g.index(ox0, y), sub_geometry.width,
                sub.cells().data() + sub_geometry.index(0, y - oy0));
  DistanceFieldParams dp;
  dp.occupied_threshold = params_.occupied_threshold;
  dp.max_distance_m = static_cast<float>(params_.max_distance_m);
  const DistanceField field(sub, dp);
  dp.inside = true;
  const DistanceField inside(sub, dp);  // obstacle cells: to the nearest free centre
  const float inv_res = static_cast<float>(1.0 / g.meters_per_cell);
  const float offset = static_cast<float>(params_.surface_offset_cells);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const std::size_t i = g.index(x, y);
      const uint8_t obstacle = is_obstacle(map.at_index(i)) ? 1 : 0;
      // Signed distance to the nearest surface, which lies `offset` cells out from the outermost obstacle
      // centres: outside, the centre distance minus the offset; inside, minus (the centre distance to the
      // nearest free cell less 1 - offset): -half a cell in a wall's outer cells at the default.
      const float d = (obstacle ? inside : field)(x - ox0, y - oy0) * inv_res;
      const float s = obstacle ? d - (1.0f - offset) : d - offset;
      table_[padded_index(x, y)] = d >= far_cells_ ? (obstacle ? -far_cells_ : far_cells_) : (obstacle ? -s : s);
      num_obstacles_ += obstacle;
      num_obstacles_ -= obstacle_[i];
      obstacle_[i] = obstacle;
    }
  }
}

bool SensorModel::update_map(const OccupancyGrid& map) {
  const GridGeometry& g = map.geometry();
  const bool same_geometry = has_map() && g.width == geometry_.width && g.height == geometry_.height &&
                             g.origin_x == geometry_.origin_x && g.origin_y == geometry_.origin_y &&
                             g.meters_per_cell == geometry_.meters_per_cell;
  if (!same_geometry) {
    set_map(map);
    return true;
  }
  // Bounding box of the cells whose obstacle status changed.
  int x0 = g.width, y0 = g.height, x1 = -1, y1 = -1;
  for (int y = 0; y < g.height; ++y) {
    const int8_t* row = map.cells().data() + g.index(0, y);
    const uint8_t* old = obstacle_.data() + g.index(0, y);
    for (int x = 0; x < g.width; ++x) {
      if ((is_obstacle(row[x]) ? 1 : 0) != old[x]) {
        x0 = std::min(x0, x), x1 = std::max(x1, x);
        y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
    }
  }
  if (x1 < 0) return false;
  // Cells farther than max_distance from every change keep their (clamped) distance.
  const int margin = static_cast<int>(std::ceil(params_.max_distance_m / g.meters_per_cell)) + 1;
  x0 = std::max(0, x0 - margin), y0 = std::max(0, y0 - margin);
  x1 = std::min(g.width, x1 + 1 + margin), y1 = std::min(g.height, y1 + 1 + margin);
  compute_window(map, x0, y0, x1, y1);
  return true;
}

void SensorModel::prepare_scan(const LaserScan& scan, const Pose2D& start_pose, const Pose2D& end_pose) {
  MovingScanParams mp;
  mp.beam_stride = params_.beam_stride;
  build_moving_scan(scan, start_pose, end_pose, mp, &rays_);
  end_x_.clear();
  end_y_.clear();
  num_no_return_ = 0;
  for (const ScanRay& r : rays_) {
    if (!r.hit()) {
      ++num_no_return_;
      continue;
    }
    end_x_.push_back(r.origin_x + r.range * r.cos_dir);
    end_y_.push_back(r.origin_y + r.range * r.sin_dir);
  }
}

double SensorModel::log_likelihood(const Pose2D& pose) const {
  if (!has_map()) return 0.0;
  // The rotation scaled to cells: endpoints (metres, end-pose frame) go straight to cell coordinates.
  const double inv_res = 1.0 / geometry_.meters_per_cell;
  const float c = static_cast<float>(std::cos(pose.theta) * inv_res);
  const float s = static_cast<float>(std::sin(pose.theta) * inv_res);
  // The particle's position in padded cell coordinates; bilinear samples sit at cell centres (-0.5).
  const float centre = params_.bilinear ? 0.5f : 0.0f;
  const float px = static_cast<float>(geometry_.world_to_grid_x(pose.x)) + kPad - centre;
  const float py = static_cast<float>(geometry_.world_to_grid_y(pose.y)) + kPad - centre;
  const float* table = table_.data();
  const int w = padded_width_;
  const float xmax = static_cast<float>(padded_width_ - 1), ymax = static_cast<float>(padded_height_ - 1);
  const std::size_t n = end_x_.size();
  double sum = static_cast<double>(num_no_return_) * no_return_log_p_;
  float acc = 0.0f;
  if (params_.bilinear) {
    for (std::size_t k = 0; k < n; ++k) {
      const float gx = px + c * end_x_[k] - s * end_y_[k];
      const float gy = py + s * end_x_[k] + c * end_y_[k];
      if (!(gx >= 0.0f && gx < xmax && gy >= 0.0f && gy < ymax)) {  // also false for NaN
        acc += far_log_p_;
        continue;
      }
      const int ix = static_cast<int>(gx), iy = static_cast<int>(gy);
      const float fx = gx - ix, fy = gy - iy;
      const float* t = table + static_cast<std::size_t>(iy) * w + ix;
      const float lo = t[0] + fx * (t[1] - t[0]);
      const float hi = t[w] + fx * (t[w + 1] - t[w]);
      acc += log_p_of_cells(lo + fy * (hi - lo));
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) {
      const float gx = px + c * end_x_[k] - s * end_y_[k];
      const float gy = py + s * end_x_[k] + c * end_y_[k];
      if (!(gx >= 0.0f && gx < xmax + 1.0f && gy >= 0.0f && gy < ymax + 1.0f)) {
        acc += far_log_p_;
        continue;
      }
      acc += log_p_of_cells(table[static_cast<std::size_t>(gy) * w + static_cast<std::size_t>(gx)]);
    }
  }
  return sum + acc;
}

}  // namespace botlab
