#include "coop_explore/mapper/pose_graph.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>
#include <ceres/ceres.h>

namespace coop_explore {
namespace mapper {

std::vector<std::string> PoseGraphOptions::Validate() const {
  std::vector<std::string> p;
  if (max_iterations < 1) p.push_back("graph max_iterations must be >= 1");
  if (!(loop_closure_loss_scale > 0.0)) p.push_back("graph loop_closure_loss_scale must be > 0");
  if (!(function_tolerance > 0.0)) p.push_back("graph function_tolerance must be > 0");
  if (large_graph_free_nodes < 0) p.push_back("graph large_graph_free_nodes must be >= 0");
  if (!(large_graph_step_tolerance >= 0.0)) p.push_back("graph large_graph_step_tolerance must be >= 0");
  return p;
}

namespace {

template <typename T>
T WrapAngle(const T& a) {
  const T two_pi(2.0 * M_PI);
  return a - two_pi * ceres::floor((a + T(M_PI)) / two_pi);
}

// Upper-triangular square root of an information matrix (falls back to the diagonal).
Eigen::Matrix3d SqrtInformation(const Eigen::Matrix3d& information) {
  Eigen::LLT<Eigen::Matrix3d> llt(information);
  if (llt.info() == Eigen::Success) return llt.matrixU();
  return information.diagonal().cwiseMax(1e-9).cwiseSqrt().asDiagonal();
}

// SPA residual of one edge: the measured relative pose against the estimated one, in `from`'s
// frame, whitened by the square root information; analytic Jacobians (automatic derivatives cost
// about twice as much on the large graphs).
class RelativePoseCost : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  RelativePoseCost(const Pose2D& z, const Eigen::Matrix3d& sqrt_info) : z_(z), sqrt_info_(sqrt_info) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* a = parameters[0];
    const double* b = parameters[1];
    const double c = std::cos(a[2]), s = std::sin(a[2]);
    const double dx = b[0] - a[0], dy = b[1] - a[1];
    const Eigen::Vector3d e(c * dx + s * dy - z_.x, -s * dx + c * dy - z_.y,
                            WrapAngle(b[2] - a[2] - z_.theta));
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = sqrt_info_ * e;
    if (!jacobians) return true;
    using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    if (jacobians[0]) {
      RowMajor3 j;
      j << -c, -s, -s * dx + c * dy,
            s, -c, -c * dx - s * dy,
            0, 0, -1;
      Eigen::Map<RowMajor3> out(jacobians[0]);
      out = sqrt_info_ * j;
    }
    if (jacobians[1]) {
      RowMajor3 j;
      j << c, s, 0,
          -s, c, 0,
           0, 0, 1;
      Eigen::Map<RowMajor3> out(jacobians[1]);
      out = sqrt_info_ * j;
    }
    return true;
  }

 private:
  const Pose2D z_;
  const Eigen::Matrix3d sqrt_info_;
};

// Stops a solve, keeping its parameters, after a successful step that lowered the cost by less
// than `tolerance` (relative): the state after that step is kept, unlike the function tolerance's
// stop, which discards the step it measured.
class StopAfterSmallStep : public ceres::IterationCallback {
 public:
  explicit StopAfterSmallStep(double tolerance) : tolerance_(tolerance) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration > 0 && it.step_is_successful && it.cost_change < tolerance_ * (it.cost + it.cost_change))
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const double tolerance_;
};

struct PriorError {
  PriorError(const Pose2D& z, const Eigen::Matrix3d& sqrt_info) : z_(z), sqrt_info_(sqrt_info) {}
  template <typename T>
  bool operator()(const T* a, T* residual) const {
    Eigen::Matrix<T, 3, 1> e;
    e(0) = a[0] - T(z_.x);
    e(1) = a[1] - T(z_.y);
    e(2) = WrapAngle(a[2] - T(z_.theta));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_info_.cast<T>() * e;
    return true;
  }
  const Pose2D z_;
  const Eigen::Matrix3d sqrt_info_;
};

}  // namespace

int PoseGraph::AddNode(const Pose2D& initial, bool fixed) {
  poses_.push_back(initial);
  fixed_.push_back(fixed);
  return static_cast<int>(poses_.size()) - 1;
}

int PoseGraph::AddEdge(const PoseGraphEdge& edge) {
  assert(edge.from >= 0 && edge.from < size() && edge.to >= 0 && edge.to < size());
  edges_.push_back(edge);
  return static_cast<int>(edges_.size()) - 1;
}

void PoseGraph::SetPrior(int node, const Pose2D& pose, const Eigen::Matrix3d& information) {
  ClearPrior(node);
  priors_.push_back({node, pose, information});
}

void PoseGraph::ClearPrior(int node) {
  for (size_t i = 0; i < priors_.size(); ++i)
    if (priors_[i].node == node) {
      priors_.erase(priors_.begin() + static_cast<long>(i));
      return;
    }
}

OptimizationSummary PoseGraph::Optimize() { return Solve(nullptr); }

OptimizationSummary PoseGraph::OptimizeRegion(const std::vector<int>& nodes) {
  std::vector<bool> in_region(poses_.size(), false);
  for (int n : nodes) in_region[static_cast<size_t>(n)] = true;
  return Solve(&in_region);
}

double PoseGraph::EdgeChi2(const PoseGraphEdge& e) const {
  const Pose2D& a = poses_[static_cast<size_t>(e.from)];
  const Pose2D& b = poses_[static_cast<size_t>(e.to)];
  const Pose2D d = Between(a, b);
  const Eigen::Vector3d err(d.x - e.measurement.x, d.y - e.measurement.y,
                            NormalizeAngle(d.theta - e.measurement.theta));
  // The residual's x, y are in a's frame, as Between gives them.
  return err.dot(e.information * err);
}

OptimizationSummary PoseGraph::Solve(const std::vector<bool>* in_region) {
  OptimizationSummary out;
  if (poses_.empty()) {
    out.converged = true;
    return out;
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto free = [&](size_t i) { return !fixed_[i] && (!in_region || (*in_region)[i]); };
  auto touches = [&](int node) { return !in_region || (*in_region)[static_cast<size_t>(node)]; };
  std::vector<std::array<double, 3>> values(poses_.size());
  for (size_t i = 0; i < poses_.size(); ++i) values[i] = {poses_[i].x, poses_[i].y, poses_[i].theta};

  ceres::Problem problem;  // owns cost and loss functions
  ceres::LossFunction* loop_loss = new ceres::CauchyLoss(options_.loop_closure_loss_scale);
  bool loss_used = false;
  for (const PoseGraphEdge& e : edges_) {
    if (!e.active || !(touches(e.from) || touches(e.to))) continue;
    auto* cost = new RelativePoseCost(e.measurement, SqrtInformation(e.information));
    ceres::LossFunction* loss = nullptr;
    if (e.type == EdgeType::kLoopClosure) {
      loss = loop_loss;
      loss_used = true;
    }
    problem.AddResidualBlock(cost, loss, values[e.from].data(), values[e.to].data());
  }
  for (const Prior& p : priors_) {
    if (!touches(p.node)) continue;
    auto* cost = new ceres::AutoDiffCostFunction<PriorError, 3, 3>(
        new PriorError(p.pose, SqrtInformation(p.information)));
    problem.AddResidualBlock(cost, nullptr, values[p.node].data());
  }
  bool any_free = false;
  for (size_t i = 0; i < poses_.size(); ++i) {
    if (!problem.HasParameterBlock(values[i].data())) continue;
    if (free(i)) {
      any_free = true;
      ++out.free_nodes;
    } else {
      problem.SetParameterBlockConstant(values[i].data());
    }
  }
  if (!loss_used) delete loop_loss;
  if (!any_free) {
    out.converged = true;
    return out;
  }
  std::vector<std::pair<size_t, double>> boundary;  // edge, chi2 before the solve
  if (in_region)
    for (size_t i = 0; i < edges_.size(); ++i) {
      const PoseGraphEdge& e = edges_[i];
      if (e.active && e.type != EdgeType::kLoopClosure && touches(e.from) != touches(e.to))
        boundary.push_back({i, EdgeChi2(e)});
    }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  // Eigen's simplicial LDLT: about twice as fast as CHOLMOD's supernodal factorisation on these
  // graphs (3 x 3 blocks: a supernode's BLAS calls do not pay off), and CXSparse is deprecated.
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE))
    solver.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  solver.max_num_iterations = options_.max_iterations;
  StopAfterSmallStep stop(options_.large_graph_step_tolerance);
  if (options_.large_graph_step_tolerance > 0.0 && out.free_nodes >= options_.large_graph_free_nodes)
    solver.callbacks.push_back(&stop);
  solver.function_tolerance = options_.function_tolerance;
  solver.num_threads = 1;
  solver.minimizer_progress_to_stdout = false;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  const auto t1 = std::chrono::steady_clock::now();
  out.build_s = std::chrono::duration<double>(t1 - t0).count();
  ceres::Solve(solver, &problem, &summary);
  out.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  for (size_t i = 0; i < poses_.size(); ++i)
    if (free(i)) poses_[i] = {values[i][0], values[i][1], NormalizeAngle(values[i][2])};
  for (const auto& [edge, before] : boundary)
    out.boundary_chi2_max = std::max(out.boundary_chi2_max, EdgeChi2(edges_[edge]) - before);
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.linear_solves = summary.num_linear_solves;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.message = summary.BriefReport();
  return out;
}

}  // namespace mapper
}  // namespace coop_explore
