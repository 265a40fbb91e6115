#include "coop_explore/mapper/pose_graph.h"

#include <memory>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_helpers.h"

namespace coop_explore {
namespace mapper {
namespace {

Eigen::Matrix3d Information(double sigma_xy, double sigma_theta) {
  return Eigen::Vector3d(1 / (sigma_xy * sigma_xy), 1 / (sigma_xy * sigma_xy),
                         1 / (sigma_theta * sigma_theta))
      .asDiagonal();
}

class PoseGraphTest : public ::testing::Test {
 protected:
  // Three laps around a 10 x 6 m rectangle, a node every 0.5 m; node 0 fixed at the truth.
  void SetUp() override {
    truth_ = testing::Route({{0, 0}, {10, 0}, {10, 6}, {0, 6}, {0, 0}, {10, 0}, {10, 6}, {0, 6}, {0, 0}},
                            0.5, 0.5);
    std::mt19937_64 rng(3);
    odom_ = testing::NoisyOdometry(truth_, 0.05, 0.05, &rng, 0.01);
    for (size_t i = 0; i < truth_.size(); ++i)
      graph_.AddNode(truth_[0] * odom_[i], i == 0);
    for (size_t i = 1; i < truth_.size(); ++i) {
      PoseGraphEdge e;
      e.from = static_cast<int>(i - 1);
      e.to = static_cast<int>(i);
      e.measurement = Between(odom_[i - 1], odom_[i]);
      e.information = Information(0.05, 0.03);
      graph_.AddEdge(e);
    }
  }
  void AddLoopClosures(double noise) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n(0.0, noise);
    for (size_t i = 0; i < truth_.size(); ++i)
      for (size_t j = i + 20; j < truth_.size(); ++j) {
        if ((truth_[i].translation() - truth_[j].translation()).norm() > 0.3) continue;
        if (std::abs(NormalizeAngle(truth_[i].theta - truth_[j].theta)) > 0.3) continue;
        PoseGraphEdge e;
        e.from = static_cast<int>(i);
        e.to = static_cast<int>(j);
        e.measurement = Between(truth_[i], truth_[j]);
        e.measurement.x += n(rng);
        e.measurement.y += n(rng);
        e.information = Information(0.02, 0.01);
        e.type = EdgeType::kLoopClosure;
        graph_.AddEdge(e);
      }
  }
  double Rmse() const {
    double sum = 0.0;
    for (size_t i = 0; i < truth_.size(); ++i)
      sum += (graph_.pose(static_cast<int>(i)).translation() - truth_[i].translation()).squaredNorm();
    return std::sqrt(sum / truth_.size());
  }
  double MaxError() const {
    double worst = 0.0;
    for (size_t i = 0; i < truth_.size(); ++i)
      worst = std::max(worst, (graph_.pose(static_cast<int>(i)).translation() - truth_[i].translation()).norm());
    return worst;
  }

  PoseGraphOptions options_;
  PoseGraph graph_{options_};
  std::vector<Pose2D> truth_, odom_;
};

TEST_F(PoseGraphTest, RecoversTheTrajectoryFromNoisyOdometryAndLoopClosures) {
  const double before = MaxError();
  AddLoopClosures(0.01);
  const OptimizationSummary s = graph_.Optimize();
  EXPECT_GT(before, 0.5);  // the drift the test starts from
  EXPECT_LT(Rmse(), 0.15) << s.message;
  EXPECT_LT(MaxError(), 0.3);
  EXPECT_THAT(graph_.pose(0), testing::IsNearPose(truth_[0], 1e-12));  // fixed
}

TEST_F(PoseGraphTest, AWrongLoopClosureDoesNotWreckTheMap) {
  AddLoopClosures(0.01);
  PoseGraphEdge wrong;  // claims the far corner is 1 m from the start
  wrong.from = 0;
  wrong.to = 25;
  wrong.measurement = {1.0, 0.0, 0.0};
  wrong.information = Information(0.02, 0.01);
  wrong.type = EdgeType::kLoopClosure;
  graph_.AddEdge(wrong);
  graph_.Optimize();
  EXPECT_LT(Rmse(), 0.15);
  EXPECT_LT(MaxError(), 0.3);
}

TEST_F(PoseGraphTest, DeactivatedEdgesAreIgnored) {
  PoseGraphEdge wrong;
  wrong.from = 0;
  wrong.to = 25;
  wrong.measurement = {1.0, 0.0, 0.0};
  wrong.information = Information(0.001, 0.001);
  const int id = graph_.AddEdge(wrong);  // odometry-typed: no robust loss, it would dominate
  graph_.DeactivateEdge(id);
  AddLoopClosures(0.01);
  graph_.Optimize();
  EXPECT_LT(Rmse(), 0.15);
}

TEST_F(PoseGraphTest, APriorAnchorsAChainWithoutAFixedNode) {
  PoseGraph graph(options_);
  graph.AddNode({5, 5, 0}, false);
  graph.AddNode({6.2, 5, 0}, false);
  PoseGraphEdge e;
  e.from = 0;
  e.to = 1;
  e.measurement = {1.0, 0.0, 0.0};
  graph.AddEdge(e);
  graph.SetPrior(0, {4, 4, 0.1}, Information(0.01, 0.01));
  graph.Optimize();
  EXPECT_THAT(graph.pose(0), testing::IsNearPose(Pose2D{4, 4, 0.1}, 1e-3));
  EXPECT_THAT(graph.pose(1), testing::IsNearPose(Pose2D{4, 4, 0.1} * Pose2D{1, 0, 0}, 1e-3));
}

TEST_F(PoseGraphTest, ARegionSolveOfALocalClosureMatchesTheFullSolve) {
  AddLoopClosures(0.01);
  for (int i = 0; i < 3; ++i) graph_.Optimize();  // settled beyond the function tolerance
  // One more node, where truth_[1] is (0.5 m from the start), with a closure to node 1.
  const Pose2D next_truth = truth_[1];
  const int last = graph_.size() - 1;
  const int added = graph_.AddNode(graph_.pose(last) * Between(truth_.back(), next_truth) * Pose2D{0.05, 0.03, 0.02},
                                   false);
  PoseGraphEdge odom;
  odom.from = last;
  odom.to = added;
  odom.measurement = Between(truth_.back(), next_truth);
  odom.information = Information(0.05, 0.03);
  graph_.AddEdge(odom);
  PoseGraphEdge closure;
  closure.from = 1;
  closure.to = added;
  closure.measurement = Between(truth_[1], next_truth);
  closure.information = Information(0.02, 0.01);
  closure.type = EdgeType::kLoopClosure;
  graph_.AddEdge(closure);
  std::vector<int> region{added};
  for (int n = 0; n < graph_.size(); ++n)
    if ((graph_.pose(n).translation() - next_truth.translation()).norm() < 3.0) region.push_back(n);
  const OptimizationSummary s = graph_.OptimizeRegion(region);
  EXPECT_LT(s.free_nodes, graph_.size() / 2);
  EXPECT_LT(s.boundary_chi2_max, 1.0);  // nothing outside the region wants to follow
  EXPECT_THAT(graph_.pose(added), testing::IsNearPose(next_truth, 0.15));
  std::vector<Pose2D> after_region;
  for (int n = 0; n < graph_.size(); ++n) after_region.push_back(graph_.pose(n));
  // The whole graph from the region's solution hardly moves: the new node started 6 cm off, and
  // about 2 cm of its correction would have spread beyond the region's edge.
  graph_.Optimize();
  for (int n = 0; n < graph_.size(); ++n)
    EXPECT_THAT(graph_.pose(n), testing::IsNearPose(after_region[static_cast<size_t>(n)], 0.03)) << n;
}

TEST_F(PoseGraphTest, ARegionSolveReportsACorrectionThatWantsToSpread) {
  // Odometry only, then the closure of the whole first lap, whose end drifted by metres (typed as a
  // match: a loop closure's robust loss would ignore so large an error).
  int lap_end = 10;  // the first return to the start
  while (lap_end < static_cast<int>(truth_.size()) &&
         (truth_[static_cast<size_t>(lap_end)].translation() - truth_[0].translation()).norm() > 1e-6)
    ++lap_end;
  ASSERT_LT(lap_end + 3, static_cast<int>(truth_.size()));
  PoseGraphEdge closure;
  closure.from = 0;
  closure.to = lap_end;
  closure.measurement = Between(truth_[0], truth_[lap_end]);
  closure.information = Information(0.02, 0.01);
  closure.type = EdgeType::kMatch;
  graph_.AddEdge(closure);
  std::vector<int> region;
  for (int n = lap_end - 3; n <= lap_end + 3; ++n) region.push_back(n);
  const OptimizationSummary local = graph_.OptimizeRegion(region);
  EXPECT_EQ(local.free_nodes, 7);
  EXPECT_GT(local.boundary_chi2_max, 9.0);  // the shipped threshold: the whole graph must follow
  for (int n = 0; n < graph_.size(); ++n)
    if (n < lap_end - 3 || n > lap_end + 3)
      EXPECT_THAT(graph_.pose(n), testing::IsNearPose(truth_[0] * odom_[static_cast<size_t>(n)], 1e-12)) << n;
  const OptimizationSummary full = graph_.Optimize();
  EXPECT_EQ(full.boundary_chi2_max, 0.0);
  EXPECT_THAT(graph_.pose(lap_end), testing::IsNearPose(truth_[static_cast<size_t>(lap_end)], 0.1));
}

// Solves of graphs with at least large_graph_free_nodes free poses stop after the first step that
// lowered the cost by less than large_graph_step_tolerance, keeping it: from far away they go on
// while the steps pay and end where the function tolerance ends, warm after a closure too, each
// with at least one factorisation less (the function tolerance computes a last step and discards
// it; on the 3,000-keyframe graph a whole-graph solve then takes 1.1 factorisations, not 2.7).
TEST_F(PoseGraphTest, LargeGraphSolvesStopAfterTheFirstSmallStep) {
  AddLoopClosures(0.01);
  ASSERT_GT(graph_.size(), 100);
  auto copy = [&](const PoseGraphOptions& o) {
    auto g = std::make_unique<PoseGraph>(o);
    for (int n = 0; n < graph_.size(); ++n) g->AddNode(graph_.pose(n), graph_.fixed(n));
    for (const PoseGraphEdge& e : graph_.edges()) g->AddEdge(e);
    return g;
  };
  PoseGraphOptions tolerance_only = options_;
  tolerance_only.large_graph_step_tolerance = 0.0;
  PoseGraphOptions large = options_;
  large.large_graph_free_nodes = 100;
  ASSERT_EQ(large.large_graph_step_tolerance, 5e-3);  // shipped
  auto reference = copy(tolerance_only);
  auto graph = copy(large);
  const OptimizationSummary cold_reference = reference->Optimize();
  const OptimizationSummary cold = graph->Optimize();
  EXPECT_GT(cold.linear_solves, 2) << cold.message;  // the drift needs several steps
  EXPECT_LT(cold.linear_solves, cold_reference.linear_solves) << cold_reference.message;
  for (int n = 0; n < graph->size(); ++n)
    EXPECT_THAT(graph->pose(n), testing::IsNearPose(reference->pose(n), 0.01)) << n;

  // Warm: a new node 0.5 m past the start, 6 cm off, closed to node 1.
  for (PoseGraph* g : {reference.get(), graph.get()}) {
    const int last = g->size() - 1;
    const Pose2D step = Between(truth_.back(), truth_[1]);
    const int added = g->AddNode(g->pose(last) * step * Pose2D{0.05, 0.03, 0.02}, false);
    PoseGraphEdge odom;
    odom.from = last;
    odom.to = added;
    odom.measurement = step;
    odom.information = Information(0.05, 0.03);
    g->AddEdge(odom);
    PoseGraphEdge closure;
    closure.from = 1;
    closure.to = added;
    closure.measurement = Between(truth_[1], truth_[1]);
    closure.information = Information(0.02, 0.01);
    closure.type = EdgeType::kLoopClosure;
    g->AddEdge(closure);
  }
  const OptimizationSummary warm_reference = reference->Optimize();
  const OptimizationSummary warm = graph->Optimize();
  // The last step the function tolerance computes is the one it discards.
  EXPECT_EQ(warm.linear_solves + 1, warm_reference.linear_solves) << warm.message;
  for (int n = 0; n < graph->size(); ++n)
    EXPECT_THAT(graph->pose(n), testing::IsNearPose(reference->pose(n), 0.01)) << n;
}

}  // namespace
}  // namespace mapper
}  // namespace coop_explore
