#ifndef COOP_EXPLORE_MAPPER_SCAN_MATCHER_H_
#define COOP_EXPLORE_MAPPER_SCAN_MATCHER_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "coop_explore/common/grid.h"
#include "coop_explore/common/pose2d.h"

namespace coop_explore {
namespace mapper {

struct ScanMatcherOptions {
  // Cell size of the likelihood field the scans are matched against.
  double field_resolution_m = 0.05;
  // Distances to the nearest map point are clamped here; points farther are outliers.
  double field_max_distance_m = 0.3;
  // Width of the Gaussian that turns a distance into a score in [0, 1].
  double score_sigma_m = 0.05;
  // Translation blocks of coarse_cells x coarse_cells cells are bounded at once (branch and bound),
  // and above them blocks of coarse_cells^2 x coarse_cells^2 cells.
  int coarse_cells = 4;
  // Angular step of the search: the smaller of this and field_resolution_m / (farthest point).
  double max_angular_step_rad = 0.01;
  double min_angular_step_rad = 0.002;
  // Gauss-Newton refinement on the interpolated distance field after the discrete search.
  int refine_iterations = 10;
  // Then point-to-line refinement on the map's points themselves (not rasterised: finer in
  // heading, which the field's cells limit to about a cell over the longest range): each scan
  // point on a line against its nearest map point within 2 cells, along the scan's normal.
  int point_refine_iterations = 5;
  // Residuals above this (m) are down-weighted (Huber).
  double refine_huber_m = 0.05;
  // A match is degenerate along a direction whose normalised translational information (the
  // eigenvalue of sum(n n^T) / inliers, in [0, 0.5]) is below this: e.g. along a corridor.
  double degeneracy_min_eigenvalue = 0.06;
  // Fewer inlier points than this (or points on lines, for the information): the match fails.
  int min_inliers = 20;
  // A point's normal comes from its two neighbours (beam order) if they are closer than this.
  double normal_max_chord_m = 0.4;

  std::vector<std::string> Validate() const;
};

// A search window around a prior pose.
struct SearchWindow {
  double linear_m = 0.3;
  double angular_rad = 0.2;
  // The search prunes every block whose bound is below this and takes only poses scoring above
  // it; the match fails when no pose of the search lattice does: for a caller that rejects low
  // scores anyway, most of a hopeless search is skipped. 0: every match returns its best pose.
  double min_score = 0.0;
};

// A distance / score field over the points of some keyframes (in `map`), to match scans against.
// Built once, then queried; immutable after construction.
class LikelihoodField {
 public:
  // Rasterises `points` (map frame) into a field covering their bounding box grown by `margin_m`
  // (the search window plus the field's max distance is a good margin). The distances are exact
  // (Euclidean, between cell centres) up to field_max_distance_m, found by stamping each point's
  // disc of that radius. With no points the field is empty (every match against it fails).
  LikelihoodField(const ScanMatcherOptions& options, const std::vector<Eigen::Vector2d>& points,
                  double margin_m);

  bool empty() const { return geometry_.size() == 0; }
  const GridGeometry& geometry() const { return geometry_; }
  // Distance (m) to the nearest map point at cell (cx, cy), clamped to field_max_distance_m.
  float distance(int cx, int cy) const { return distance_.at(cx, cy); }
  float score(int cx, int cy) const { return score_.at(cx, cy); }
  // Upper bound of score() over the block of coarse_cells x coarse_cells cells whose lower-left
  // cell is (cx, cy).
  float coarseScore(int cx, int cy) const { return coarse_.at(cx, cy); }
  // The same over the block of coarse_cells^2 x coarse_cells^2 cells (the search's top level).
  float blockScore(int cx, int cy) const { return block_.at(cx, cy); }
  // Bilinear interpolation of the distance at a world point, with its gradient; returns the max
  // distance (and zero gradient) outside the field.
  double interpolateDistance(const Eigen::Vector2d& p, Eigen::Vector2d* gradient) const;
  // The map point nearest to `p` among those rasterised within `radius_cells` cells of p's cell
  // (one point is kept per cell), or null.
  const Eigen::Vector2d* nearestPoint(const Eigen::Vector2d& p, int radius_cells) const;

 private:
  GridGeometry geometry_;
  double max_distance_m_;
  Grid<float> distance_;
  Grid<float> score_;
  Grid<float> coarse_;
  Grid<float> block_;
  std::vector<Eigen::Vector2d> points_;
  Grid<int> point_index_;  // a point rasterised into the cell, -1 none
};

struct MatchResult {
  bool success = false;
  std::string failure;         // why it failed (success false)
  Pose2D pose;                 // best pose of base_link in map (the prior kept along a degeneracy)
  double score = 0.0;          // mean point score at `pose`, in [0, 1]
  double inlier_fraction = 0.0;
  bool degenerate = false;     // the translation is unconstrained along `degenerate_direction`
  Eigen::Vector2d degenerate_direction = Eigen::Vector2d::Zero();  // unit, in map
  // Normalised point-to-line information of the match (sum of J^T J / points on lines, with J
  // the derivative of a point's distance along its scan normal by x, y, theta in map); small
  // along a degenerate direction.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
};

// Correlative scan matcher (exact branch-and-bound search over the window on a likelihood field,
// then Gauss-Newton refinement on the distance field), with degeneracy detection: along a
// direction the scene does not constrain (a featureless corridor), the prior's translation is
// kept instead of the arbitrary best match. Stateless and thread-safe.
class ScanMatcher {
 public:
  explicit ScanMatcher(const ScanMatcherOptions& options) : options_(options) {}

  // Matches `points` (in base_link, in beam order: normals come from neighbours) against `field`, searching `window` around `prior` (base_link
  // in map). Fails (success false, with a reason) on an empty field or too few inliers.
  MatchResult Match(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                    const Pose2D& prior, const SearchWindow& window) const;

  const ScanMatcherOptions& options() const { return options_; }

 private:
  Pose2D RefineOnPoints(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                        const std::vector<Eigen::Vector2d>& normals, const Pose2D& start) const;
  Pose2D Refine(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                const Pose2D& start, int iterations, Eigen::Matrix3d* information,
                int* inliers) const;

  const ScanMatcherOptions options_;
};

}  // namespace mapper
}  // namespace coop_explore

#endif  // COOP_EXPLORE_MAPPER_SCAN_MATCHER_H_
