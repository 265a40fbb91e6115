#ifndef COOP_EXPLORE_MAPPER_POSE_GRAPH_H_
#define COOP_EXPLORE_MAPPER_POSE_GRAPH_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/pose2d.h"

namespace coop_explore {
namespace mapper {

struct PoseGraphOptions {
  int max_iterations = 30;
  // Solves with at least large_graph_free_nodes free poses stop after the first step that lowered
  // the cost by less than large_graph_step_tolerance (relative), keeping that step. Each step is
  // one sparse Cholesky factorisation of the whole graph (about 13 ms at 3,000 keyframes), and
  // the function tolerance costs one more: Ceres computes the next step, finds its change below
  // the tolerance and discards it. Such a solve starts from the last optimum plus the new
  // keyframes: on the 3,000-keyframe hospital graph whole-graph solves took 1.1 factorisations on
  // average instead of 2.7, with the same accuracy. After a large correction the steps stay large
  // and the solve goes on (up to max_iterations). 0 = off.
  int large_graph_free_nodes = 1500;
  double large_graph_step_tolerance = 5e-3;
  // Scale (in standard deviations) of the Cauchy loss on loop-closure edges: a wrong closure
  // stops pulling once its error exceeds a few of these.
  double loop_closure_loss_scale = 1.0;
  double function_tolerance = 1e-4;

  std::vector<std::string> Validate() const;
};

enum class EdgeType { kOdometry, kMatch, kLoopClosure };

struct PoseGraphEdge {
  int from = -1;
  int to = -1;
  Pose2D measurement;                                   // `to` in `from`'s frame
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();  // of (x, y, theta) in `from`'s frame
  EdgeType type = EdgeType::kOdometry;
  bool active = true;
};

struct OptimizationSummary {
  bool converged = false;
  int iterations = 0;     // Ceres' count, with the initial evaluation
  int linear_solves = 0;  // sparse Cholesky factorisations
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double build_s = 0.0;   // residual blocks added to the Ceres problem
  double solve_s = 0.0;   // Ceres Solve (preprocessing, iterations)
  int free_nodes = 0;     // poses the solve could move
  // OptimizeRegion: the largest increase of chi2 (whitened squared error) by the solve over the
  // odometry and match edges between the region and the rest (0 for Optimize): large when the
  // correction would spread beyond the region.
  double boundary_chi2_max = 0.0;
  std::string message;
};

// Sparse pose adjustment (Konolige et al. 2010) over 2D poses, solved with Ceres (sparse Cholesky,
// Levenberg-Marquardt). Nodes are dense ids from 0 in insertion order; fixed nodes are held
// constant (the known start poses), and unary priors anchor chains with no fixed node. Loop-closure
// edges carry a Cauchy loss, the other edges none. Not thread-safe.
class PoseGraph {
 public:
  explicit PoseGraph(const PoseGraphOptions& options) : options_(options) {}
  PoseGraph(const PoseGraph&) = delete;
  PoseGraph& operator=(const PoseGraph&) = delete;

  // Returns the new node's id.
  int AddNode(const Pose2D& initial, bool fixed);
  // Returns the edge's id. Both nodes must exist (asserted: a programmer error otherwise).
  int AddEdge(const PoseGraphEdge& edge);
  // Edges are never erased (ids stay valid); an inactive edge is ignored by Optimize().
  void DeactivateEdge(int edge_id) { edges_[static_cast<size_t>(edge_id)].active = false; }
  void SetPrior(int node, const Pose2D& pose, const Eigen::Matrix3d& information);
  void ClearPrior(int node);

  // Optimizes all poses (in place) from their current values.
  OptimizationSummary Optimize();
  // Optimizes only the poses of `nodes` (ids; fixed nodes stay fixed), holding every other pose at
  // its current value: the edges and priors with an end in `nodes` enter the problem, the rest is
  // left out. Cheaper than Optimize() when a loop closure moves only a part of a large graph.
  OptimizationSummary OptimizeRegion(const std::vector<int>& nodes);
  // chi2 (whitened squared error) of an edge at the current poses.
  double EdgeChi2(const PoseGraphEdge& edge) const;

  int size() const { return static_cast<int>(poses_.size()); }
  const Pose2D& pose(int node) const { return poses_[static_cast<size_t>(node)]; }
  void setPose(int node, const Pose2D& pose) { poses_[static_cast<size_t>(node)] = pose; }
  bool fixed(int node) const { return fixed_[static_cast<size_t>(node)]; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }

 private:
  struct Prior {
    int node;
    Pose2D pose;
    Eigen::Matrix3d information;
  };
  // in_region null: every pose is free (except fixed ones).
  OptimizationSummary Solve(const std::vector<bool>* in_region);

  const PoseGraphOptions options_;
  std::vector<Pose2D> poses_;
  std::vector<bool> fixed_;
  std::vector<PoseGraphEdge> edges_;
  std::vector<Prior> priors_;
};

}  // namespace mapper
}  // namespace coop_explore

#endif  // COOP_EXPLORE_MAPPER_POSE_GRAPH_H_
