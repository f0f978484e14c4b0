#pragma once
// An SE(2) pose graph and its optimisation by sparse Gauss-Newton (Grisetti et al., "A tutorial on
// graph-based SLAM", 2010): nodes are robot poses, an edge i -> j holds a measured pose of j in i's
// frame and its information matrix; the error of an edge is e = t2v(z_ij^-1 (+) (x_i^-1 (+) x_j)).
// The normal equations are solved with Eigen's SimplicialLDLT. Edges marked robust are weighted by the
// Huber kernel on sqrt(e' Omega e), so one wrong loop closure pulls with bounded force instead of
// wrecking the map; a disabled edge is left out. Node 0 is held fixed (gauge).
#include <vector>

#include <Eigen/Core>

#include "common/pose.hpp"

namespace botlab {

struct PoseGraphEdge {
  int from = 0, to = 0;
  Pose2D measurement;                                   // pose of `to` in the frame of `from`
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  bool robust = false;                                  // Huber-weighted (loop closures)
  bool enabled = true;                                  // false: switched off (left out of the optimisation)
};

struct PoseGraphParams {
  int max_iterations = 15;
  double huber_delta = 1.0;          // in units of the edge's standard deviation (sqrt of chi^2)
  double stop_step = 1e-5;           // stop when the largest update component is below this
};

struct PoseGraphResult {
  int iterations = 0;
  double initial_chi2 = 0, final_chi2 = 0;  // robust-weighted sums
};

class PoseGraph {
 public:
  int add_node(const Pose2D& p) {
    nodes_.push_back(p);
    return static_cast<int>(nodes_.size()) - 1;
  }
  void add_edge(const PoseGraphEdge& e) { edges_.push_back(e); }
  const std::vector<Pose2D>& nodes() const { return nodes_; }
  std::vector<Pose2D>& mutable_nodes() { return nodes_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  void set_edge_enabled(std::size_t i, bool on) { edges_.at(i).enabled = on; }
  std::size_t size() const { return nodes_.size(); }

  PoseGraphResult optimize(const PoseGraphParams& params = {});
  // The error vector of an edge at the current node estimates.
  Eigen::Vector3d edge_error(const PoseGraphEdge& e) const;
  double chi2(const PoseGraphParams& params = {}) const;

 private:
  std::vector<Pose2D> nodes_;
  std::vector<PoseGraphEdge> edges_;
};

// A diagonal information matrix from standard deviations.
Eigen::Matrix3d information_from_sigmas(double sigma_xy, double sigma_theta);

}  // namespace botlab
