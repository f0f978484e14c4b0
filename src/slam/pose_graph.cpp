#include "slam/pose_graph.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

namespace botlab {

Eigen::Matrix3d information_from_sigmas(double sigma_xy, double sigma_theta) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m(0, 0) = m(1, 1) = 1.0 / (sigma_xy * sigma_xy);
  m(2, 2) = 1.0 / (sigma_theta * sigma_theta);
  return m;
}

Eigen::Vector3d PoseGraph::edge_error(const PoseGraphEdge& e) const {
  const Pose2D d = relative(e.measurement, relative(nodes_[e.from], nodes_[e.to]));
  return {d.x, d.y, d.theta};
}

namespace {
double robust_weight(double chi2, double delta, bool robust) {
  if (!robust) return 1.0;
  const double r = std::sqrt(chi2);
  return r <= delta ? 1.0 : delta / r;  // Huber: IRLS weight
}
}  // namespace

double PoseGraph::chi2(const PoseGraphParams& params) const {
  double s = 0;
  for (const auto& e : edges_) {
    if (!e.enabled) continue;
    const Eigen::Vector3d err = edge_error(e);
    const double c = err.dot(e.information * err);
    s += robust_weight(c, params.huber_delta, e.robust) * c;
  }
  return s;
}

PoseGraphResult PoseGraph::optimize(const PoseGraphParams& params) {
  PoseGraphResult res;
  res.initial_chi2 = chi2(params);
  const int n = static_cast<int>(nodes_.size());
  if (n < 2 || edges_.empty()) {
    res.final_chi2 = res.initial_chi2;
    return res;
  }
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(edges_.size() * 36 + 3);
  Eigen::VectorXd b(3 * n);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool analysed = false;
  for (int it = 0; it < params.max_iterations; ++it) {
    trip.clear();
    b.setZero();
    for (const auto& e : edges_) {
      if (!e.enabled) continue;
      const Pose2D& xi = nodes_[e.from];
      const Pose2D& xj = nodes_[e.to];
      const double ci = std::cos(xi.theta), si = std::sin(xi.theta);
      const double cz = std::cos(e.measurement.theta), sz = std::sin(e.measurement.theta);
      Eigen::Matrix2d Ri, Rz, dRi;
      Ri << ci, -si, si, ci;
      Rz << cz, -sz, sz, cz;
      dRi << -si, -ci, ci, -si;  // d Ri / d theta_i
      const Eigen::Vector2d dt(xj.x - xi.x, xj.y - xi.y);
      const Eigen::Vector3d err = edge_error(e);
      // Jacobians of e w.r.t. x_i (A) and x_j (B) (Grisetti et al. 2010, eq. 31-32).
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero(), B = Eigen::Matrix3d::Zero();
      A.block<2, 2>(0, 0) = -Rz.transpose() * Ri.transpose();
      A.block<2, 1>(0, 2) = Rz.transpose() * dRi.transpose() * dt;
      A(2, 2) = -1;
      B.block<2, 2>(0, 0) = Rz.transpose() * Ri.transpose();
      B(2, 2) = 1;
      const double w = robust_weight(err.dot(e.information * err), params.huber_delta, e.robust);
      const Eigen::Matrix3d O = w * e.information;
      const Eigen::Matrix3d Hii = A.transpose() * O * A, Hij = A.transpose() * O * B, Hjj = B.transpose() * O * B;
      b.segment<3>(3 * e.from) += A.transpose() * O * err;
      b.segment<3>(3 * e.to) += B.transpose() * O * err;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          trip.emplace_back(3 * e.from + r, 3 * e.from + c, Hii(r, c));
          trip.emplace_back(3 * e.from + r, 3 * e.to + c, Hij(r, c));
          trip.emplace_back(3 * e.to + r, 3 * e.from + c, Hij(c, r));
          trip.emplace_back(3 * e.to + r, 3 * e.to + c, Hjj(r, c));
        }
    }
    for (int k = 0; k < 3; ++k) trip.emplace_back(k, k, 1e12);  // node 0 fixed
    Eigen::SparseMatrix<double> H(3 * n, 3 * n);
    H.setFromTriplets(trip.begin(), trip.end());
    if (!analysed) {
      solver.analyzePattern(H);
      analysed = true;
    }
    solver.factorize(H);
    if (solver.info() != Eigen::Success) break;
    const Eigen::VectorXd dx = solver.solve(-b);
    if (!dx.allFinite()) break;
    for (int i = 0; i < n; ++i) {
      nodes_[i].x += dx(3 * i);
      nodes_[i].y += dx(3 * i + 1);
      nodes_[i].theta = wrap_angle(nodes_[i].theta + dx(3 * i + 2));
    }
    res.iterations = it + 1;
    if (dx.cwiseAbs().maxCoeff() < params.stop_step) break;
  }
  res.final_chi2 = chi2(params);
  return res;
}

}  // namespace botlab
