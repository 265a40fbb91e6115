#include "coop_explore/mapper/scan_matcher.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace coop_explore {
namespace mapper {

std::vector<std::string> ScanMatcherOptions::Validate() const {
  std::vector<std::string> p;
  if (!(field_resolution_m > 0.0 && field_resolution_m <= 0.5))
    p.push_back("matcher field_resolution_m must be in (0, 0.5]");
  if (!(field_max_distance_m > field_resolution_m))
    p.push_back("matcher field_max_distance_m must exceed field_resolution_m");
  if (!(score_sigma_m > 0.0)) p.push_back("matcher score_sigma_m must be > 0");
  if (coarse_cells < 1 || coarse_cells > 64) p.push_back("matcher coarse_cells must be in [1, 64]");
  if (!(min_angular_step_rad > 0.0 && max_angular_step_rad >= min_angular_step_rad))
    p.push_back("matcher angular steps must satisfy 0 < min_angular_step_rad <= max_angular_step_rad");
  if (refine_iterations < 0) p.push_back("matcher refine_iterations must be >= 0");
  if (point_refine_iterations < 0) p.push_back("matcher point_refine_iterations must be >= 0");
  if (!(refine_huber_m > 0.0)) p.push_back("matcher refine_huber_m must be > 0");
  if (!(degeneracy_min_eigenvalue >= 0.0 && degeneracy_min_eigenvalue < 0.5))
    p.push_back("matcher degeneracy_min_eigenvalue must be in [0, 0.5)");
  if (min_inliers < 3) p.push_back("matcher min_inliers must be >= 3");
  if (!(normal_max_chord_m > 0.0)) p.push_back("matcher normal_max_chord_m must be > 0");
  return p;
}

LikelihoodField::LikelihoodField(const ScanMatcherOptions& options,
                                 const std::vector<Eigen::Vector2d>& points, double margin_m)
    : max_distance_m_(options.field_max_distance_m) {
  if (points.empty()) return;
  Eigen::Vector2d lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double res = options.field_resolution_m;
  geometry_.resolution_m = res;
  geometry_.origin = {std::floor((lo.x() - margin_m) / res) * res,
                      std::floor((lo.y() - margin_m) / res) * res};
  geometry_.width = static_cast<int>(std::ceil((hi.x() + margin_m - geometry_.origin.x()) / res)) + 1;
  geometry_.height = static_cast<int>(std::ceil((hi.y() + margin_m - geometry_.origin.y()) / res)) + 1;

  point_index_ = Grid<int>(geometry_, -1);
  points_ = points;
  const int width = geometry_.width, height = geometry_.height;
  // Squared distance (cells) from each cell to the nearest point's cell, wanted only up to the
  // clamp: every point stamps its disc of `reach` cells. A distance transform of the whole field
  // costs per cell, and the field is mostly farther than the clamp from every point (the window
  // margin around a local map of a few keyframes).
  const int reach = static_cast<int>(std::ceil(max_distance_m_ / res));
  const int reach2 = reach * reach;
  constexpr uint16_t kFar = std::numeric_limits<uint16_t>::max();
  std::vector<uint16_t> nearest2(static_cast<size_t>(width) * height, kFar);
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector2i c = geometry_.worldToCell(points[i]);
    if (!geometry_.contains(c.x(), c.y())) continue;
    int& index = point_index_.at(c.x(), c.y());
    const bool stamped = index >= 0;
    index = static_cast<int>(i);
    if (stamped) continue;
    for (int dy = std::max(-reach, -c.y()); dy <= std::min(reach, height - 1 - c.y()); ++dy) {
      const int span = static_cast<int>(std::sqrt(static_cast<double>(reach2 - dy * dy)));
      const int x0 = std::max(c.x() - span, 0), x1 = std::min(c.x() + span, width - 1);
      uint16_t* row = nearest2.data() + static_cast<size_t>(c.y() + dy) * width;
      for (int x = x0; x <= x1; ++x) {
        const uint16_t d2 = static_cast<uint16_t>((x - c.x()) * (x - c.x()) + dy * dy);
        row[x] = std::min(row[x], d2);
      }
    }
  }
  // Distance and score by squared cell distance, one entry past the disc for "far".
  const double inv2s2 = 1.0 / (2.0 * options.score_sigma_m * options.score_sigma_m);
  std::vector<float> distance_of(static_cast<size_t>(reach2) + 2), score_of(distance_of.size());
  for (size_t d2 = 0; d2 < distance_of.size(); ++d2) {
    const double d = d2 > static_cast<size_t>(reach2)
                         ? max_distance_m_
                         : std::min<double>(std::sqrt(static_cast<float>(d2)) * res, max_distance_m_);
    distance_of[d2] = static_cast<float>(d);
    score_of[d2] = d >= max_distance_m_ ? 0.0f : static_cast<float>(std::exp(-d * d * inv2s2));
  }
  distance_ = Grid<float>(geometry_, static_cast<float>(max_distance_m_));
  score_ = Grid<float>(geometry_, 0.0f);
  for (size_t i = 0; i < nearest2.size(); ++i) {
    const size_t d2 = std::min<size_t>(nearest2[i], static_cast<size_t>(reach2) + 1);
    distance_.cells[i] = distance_of[d2];
    score_.cells[i] = score_of[d2];
  }
  // coarse(x, y) = max of score over [x, x + k) x [y, y + k), and block(x, y) the same over
  // [x, x + k^2)^2 = max of coarse at strides of k: separable sliding maxima, row by row.
  const int k = options.coarse_cells;
  const auto sliding_max = [width, height](const Grid<float>& in, int count, int stride) {
    Grid<float> rows = in;
    for (int y = 0; y < height; ++y) {
      float* out = rows.cells.data() + static_cast<size_t>(y) * width;
      const float* src = in.cells.data() + static_cast<size_t>(y) * width;
      for (int i = 1; i < count; ++i)
        for (int x = 0; x + i * stride < width; ++x) out[x] = std::max(out[x], src[x + i * stride]);
    }
    Grid<float> both = rows;
    for (int y = 0; y < height; ++y) {
      float* out = both.cells.data() + static_cast<size_t>(y) * width;
      for (int i = 1; i < count && y + i * stride < height; ++i) {
        const float* src = rows.cells.data() + static_cast<size_t>(y + i * stride) * width;
        for (int x = 0; x < width; ++x) out[x] = std::max(out[x], src[x]);
      }
    }
    return both;
  };
  coarse_ = sliding_max(score_, k, 1);
  block_ = sliding_max(coarse_, k, k);
}

double LikelihoodField::interpolateDistance(const Eigen::Vector2d& p,
                                            Eigen::Vector2d* gradient) const {
  gradient->setZero();
  const double res = geometry_.resolution_m;
  const double u = (p.x() - geometry_.origin.x()) / res - 0.5;
  const double v = (p.y() - geometry_.origin.y()) / res - 0.5;
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  if (i < 0 || j < 0 || i + 1 >= geometry_.width || j + 1 >= geometry_.height) return max_distance_m_;
  const double fx = u - i, fy = v - j;
  const double d00 = distance_.at(i, j), d10 = distance_.at(i + 1, j);
  const double d01 = distance_.at(i, j + 1), d11 = distance_.at(i + 1, j + 1);
  gradient->x() = ((1 - fy) * (d10 - d00) + fy * (d11 - d01)) / res;
  gradient->y() = ((1 - fx) * (d01 - d00) + fx * (d11 - d10)) / res;
  return (1 - fy) * ((1 - fx) * d00 + fx * d10) + fy * ((1 - fx) * d01 + fx * d11);
}

const Eigen::Vector2d* LikelihoodField::nearestPoint(const Eigen::Vector2d& p, int radius_cells) const {
  const Eigen::Vector2i c = geometry_.worldToCell(p);
  const Eigen::Vector2d* best = nullptr;
  double best_d2 = 1e300;
  for (int y = c.y() - radius_cells; y <= c.y() + radius_cells; ++y)
    for (int x = c.x() - radius_cells; x <= c.x() + radius_cells; ++x) {
      if (!geometry_.contains(x, y)) continue;
      const int i = point_index_.at(x, y);
      if (i < 0) continue;
      const double d2 = (points_[static_cast<size_t>(i)] - p).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = &points_[static_cast<size_t>(i)];
      }
    }
  return best;
}

namespace {

// The unit normal (base_link) of each point that lies on a line with its two neighbours in beam
// order (chord shorter than max_chord_m, middle point within 0.3 cells of it); zero otherwise.
std::vector<Eigen::Vector2d> LineNormals(const std::vector<Eigen::Vector2d>& points, double max_chord_m,
                                         double resolution_m) {
  std::vector<Eigen::Vector2d> normals(points.size(), Eigen::Vector2d::Zero());
  for (size_t i = 1; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d chord = points[i + 1] - points[i - 1];
    if (chord.norm() > max_chord_m || chord.norm() < 1e-6) continue;
    const Eigen::Vector2d dir = chord.normalized();
    const Eigen::Vector2d n(-dir.y(), dir.x());
    if (std::abs(n.dot(points[i] - points[i - 1])) > 0.3 * resolution_m) continue;
    normals[i] = n;
  }
  return normals;
}

struct Candidate {
  float bound;
  int angle;
  int bx, by;
};

// The cell box of one angle's points.
struct Box {
  int min_x = std::numeric_limits<int>::max(), min_y = std::numeric_limits<int>::max();
  int max_x = std::numeric_limits<int>::min(), max_y = std::numeric_limits<int>::min();
};

// out[i] = the mean of value(cell + shifts[i]) over `cells`, for kCount shifts in one pass over
// the points: each sum adds in point order, as a single sum would (the same result to the bit),
// and the sums of different shifts do not wait for each other. At a level of blocks `extent`
// cells wide a block that starts left of or below the field is bounded by the one at its edge,
// which covers the block's part inside; cells beyond the field add nothing.
template <int kCount, typename Value>
void SumShifts(const std::vector<Eigen::Vector2i>& cells, const Box& box, const Eigen::Vector2i* shifts,
               int extent, const GridGeometry& g, double n, const Value& value, float* out) {
  double s[kCount] = {};
  if (cells.empty()) {  // no point lands in the field at any shift (the box would be inverted)
    for (int i = 0; i < kCount; ++i) out[i] = 0.0f;
    return;
  }
  int lo_x = shifts[0].x(), hi_x = lo_x, lo_y = shifts[0].y(), hi_y = lo_y;
  for (int i = 1; i < kCount; ++i) {
    lo_x = std::min(lo_x, shifts[i].x());
    hi_x = std::max(hi_x, shifts[i].x());
    lo_y = std::min(lo_y, shifts[i].y());
    hi_y = std::max(hi_y, shifts[i].y());
  }
  if (box.min_x + lo_x >= 0 && box.min_y + lo_y >= 0 && box.max_x + hi_x < g.width &&
      box.max_y + hi_y < g.height) {
    for (const auto& cell : cells)
      for (int i = 0; i < kCount; ++i) s[i] += value(cell.x() + shifts[i].x(), cell.y() + shifts[i].y());
  } else {
    for (const auto& cell : cells)
      for (int i = 0; i < kCount; ++i) {
        const int x = cell.x() + shifts[i].x(), y = cell.y() + shifts[i].y();
        const bool inside = x > -extent && y > -extent && x < g.width && y < g.height;
        const float v = value(std::clamp(x, 0, g.width - 1), std::clamp(y, 0, g.height - 1));
        s[i] += inside ? v : 0.0f;  // + 0.0 leaves a sum unchanged
      }
  }
  for (int i = 0; i < kCount; ++i) out[i] = static_cast<float>(s[i] / n);
}

constexpr int kMaxShifts = 16;

// SumShifts for `count` <= kMaxShifts shifts (padded to a power of two with copies of the last).
template <typename Value>
void SumShifts(const std::vector<Eigen::Vector2i>& cells, const Box& box,
               std::array<Eigen::Vector2i, kMaxShifts>* shifts, int count, int extent,
               const GridGeometry& g, double n, const Value& value, float* out) {
  int padded = 1;
  while (padded < count) padded *= 2;
  for (int i = count; i < padded; ++i) (*shifts)[static_cast<size_t>(i)] = (*shifts)[static_cast<size_t>(count - 1)];
  const Eigen::Vector2i* d = shifts->data();
  switch (padded) {
    case 1: return SumShifts<1>(cells, box, d, extent, g, n, value, out);
    case 2: return SumShifts<2>(cells, box, d, extent, g, n, value, out);
    case 4: return SumShifts<4>(cells, box, d, extent, g, n, value, out);
    case 8: return SumShifts<8>(cells, box, d, extent, g, n, value, out);
    default: return SumShifts<16>(cells, box, d, extent, g, n, value, out);
  }
}

}  // namespace

MatchResult ScanMatcher::Match(const LikelihoodField& field,
                               const std::vector<Eigen::Vector2d>& points, const Pose2D& prior,
                               const SearchWindow& window) const {
  MatchResult result;
  result.pose = prior;
  if (field.empty()) {
    result.failure = "nothing to match against";
    return result;
  }
  if (static_cast<int>(points.size()) < options_.min_inliers) {
    result.failure = "too few scan points (" + std::to_string(points.size()) + ")";
    return result;
  }
  const GridGeometry& g = field.geometry();
  const double res = g.resolution_m;
  double max_range = 0.0;
  for (const auto& p : points) max_range = std::max(max_range, p.norm());
  const double step = std::clamp(res / std::max(max_range, 1e-3), options_.min_angular_step_rad,
                                 options_.max_angular_step_rad);
  const int n_angles = static_cast<int>(std::ceil(window.angular_rad / step));
  const int w = static_cast<int>(std::ceil(window.linear_m / res));
  const int k = options_.coarse_cells;
  const double n = static_cast<double>(points.size());

  // Cells of the points rotated by each candidate angle, at the prior translation. The search
  // shifts them by at most w cells, and a bound looks up to k^2 - 1 cells left and below: a
  // point farther outside the field adds nothing at any shift (its sums are the same without it)
  // and is left out, so that the others sum without bounds checks more often.
  const int reach = w + k * k;
  std::vector<std::vector<Eigen::Vector2i>> cells(2 * n_angles + 1);
  for (int a = -n_angles; a <= n_angles; ++a) {
    const Pose2D pose{prior.x, prior.y, prior.theta + a * step};
    auto& c = cells[a + n_angles];
    c.reserve(points.size());
    for (const auto& p : points) {
      const Eigen::Vector2i cell = g.worldToCell(pose * p);
      if (cell.x() > -reach && cell.y() > -reach && cell.x() < g.width + w && cell.y() < g.height + w)
        c.push_back(cell);
    }
  }
  // Each angle's cell box, so that a shift that keeps every cell inside the field sums without
  // bounds checks.
  std::vector<Box> boxes(cells.size());
  for (size_t a = 0; a < cells.size(); ++a)
    for (const auto& cell : cells[a]) {
      Box& box = boxes[a];
      box.min_x = std::min(box.min_x, cell.x());
      box.min_y = std::min(box.min_y, cell.y());
      box.max_x = std::max(box.max_x, cell.x());
      box.max_y = std::max(box.max_y, cell.y());
    }
  // Best first, level by level (blocks of k^2 cells, of k cells, cells); a block is pruned only
  // when its bound is below the best score found, so every cell of the best score is reached
  // and the tie rule (closest to the prior) sees all of them. Bounds stay bounds: every level
  // sums in the same order, and rounding is monotone.
  const auto block = [&field](int x, int y) { return field.blockScore(x, y); };
  const auto coarse = [&field](int x, int y) { return field.coarseScore(x, y); };
  const auto cell = [&field](int x, int y) { return field.score(x, y); };
  const int big = k * k;
  std::array<Eigen::Vector2i, kMaxShifts> shifts;
  float sums[kMaxShifts];
  // The shifts of one block's sub-blocks `size` wide from (x0, y0), up to `w`, x outer, at most
  // kMaxShifts at a time: visit(count) after each batch, with the batch in shifts[0, count)
  // (SumShifts pads only the entries after those).
  const auto for_shifts = [&](int x0, int y0, int span, int size, const auto& visit) {
    int count = 0;
    for (int x = x0; x < std::min(x0 + span, w + 1); x += size)
      for (int y = y0; y < std::min(y0 + span, w + 1); y += size) {
        shifts[static_cast<size_t>(count++)] = {x, y};
        if (count == kMaxShifts) {
          visit(count);
          count = 0;
        }
      }
    if (count > 0) visit(count);
  };
  std::vector<Candidate> blocks;
  for (int a = 0; a < static_cast<int>(cells.size()); ++a)
    for_shifts(-w, -w, 2 * w + 1, big, [&](int count) {
      SumShifts(cells[static_cast<size_t>(a)], boxes[static_cast<size_t>(a)], &shifts, count, big, g, n,
                block, sums);
      for (int i = 0; i < count; ++i) blocks.push_back({sums[i], a, shifts[static_cast<size_t>(i)].x(), shifts[static_cast<size_t>(i)].y()});
    });
  const auto by_bound = [](const Candidate& l, const Candidate& r) { return l.bound > r.bound; };
  std::sort(blocks.begin(), blocks.end(), by_bound);
  float best = window.min_score > 0.0 ? static_cast<float>(window.min_score) : -1.0f;
  bool found = false;
  int best_a = n_angles, best_x = 0, best_y = 0;
  auto closer_to_prior = [&](int a, int x, int y) {
    return std::abs(a - n_angles) + std::abs(x) + std::abs(y) <
           std::abs(best_a - n_angles) + std::abs(best_x) + std::abs(best_y);
  };
  std::vector<Candidate> children;
  for (const Candidate& b : blocks) {
    if (b.bound < best) break;
    const std::vector<Eigen::Vector2i>& angle_cells = cells[static_cast<size_t>(b.angle)];
    const Box& box = boxes[static_cast<size_t>(b.angle)];
    children.clear();
    for_shifts(b.bx, b.by, big, k, [&](int count) {
      SumShifts(angle_cells, box, &shifts, count, k, g, n, coarse, sums);
      for (int i = 0; i < count; ++i)
        children.push_back({sums[i], b.angle, shifts[static_cast<size_t>(i)].x(), shifts[static_cast<size_t>(i)].y()});
    });
    std::sort(children.begin(), children.end(), by_bound);
    for (const Candidate& c : children) {
      if (c.bound < best) break;
      for_shifts(c.bx, c.by, k, 1, [&](int count) {
          SumShifts(angle_cells, box, &shifts, count, 1, g, n, cell, sums);
        for (int i = 0; i < count; ++i) {
          const float s = sums[i];
          const int x = shifts[static_cast<size_t>(i)].x(), y = shifts[static_cast<size_t>(i)].y();
          if (s > best || (found && s == best && closer_to_prior(c.angle, x, y))) {
            found = true;
            best = s;
            best_a = c.angle;
            best_x = x;
            best_y = y;
          }
        }
      });
    }
  }
  if (!found) {
    result.failure = "no pose in the window scores above " + std::to_string(window.min_score);
    return result;
  }
  const Pose2D discrete{prior.x + best_x * res, prior.y + best_y * res,
                        NormalizeAngle(prior.theta + (best_a - n_angles) * step)};

  int inliers = 0;
  Eigen::Matrix3d info;
  Pose2D refined = Refine(field, points, discrete, options_.refine_iterations, &info, &inliers);
  // Refinement must stay in the window; otherwise keep the discrete optimum.
  if (std::abs(refined.x - prior.x) > window.linear_m + res ||
      std::abs(refined.y - prior.y) > window.linear_m + res ||
      std::abs(NormalizeAngle(refined.theta - prior.theta)) > window.angular_rad + step) {
    refined = Refine(field, points, discrete, 0, &info, &inliers);
  }
  if (inliers < options_.min_inliers) {
    result.failure = "too few inliers (" + std::to_string(inliers) + ")";
    return result;
  }
  const std::vector<Eigen::Vector2d> normals =
      LineNormals(points, options_.normal_max_chord_m, options_.field_resolution_m);
  if (options_.point_refine_iterations > 0) {
    const Pose2D fine = RefineOnPoints(field, points, normals, refined);
    if (std::abs(fine.x - prior.x) <= window.linear_m + res && std::abs(fine.y - prior.y) <= window.linear_m + res &&
        std::abs(NormalizeAngle(fine.theta - prior.theta)) <= window.angular_rad + step)
      refined = fine;
  }
  // Information from the scan's own line normals (point-to-line), not from the field's gradient:
  // a rasterised wall has gaps between sparse far points, which would fake constraints.
  Eigen::Matrix3d normalized = Eigen::Matrix3d::Zero();
  int with_normal = 0;
  {
    const double c = std::cos(refined.theta), sn = std::sin(refined.theta);
    const double inlier_d = 2.0 * options_.refine_huber_m;
    for (size_t i = 1; i + 1 < points.size(); ++i) {
      const Eigen::Vector2d& n_base = normals[i];
      if (n_base.isZero()) continue;
      Eigen::Vector2d grad;
      if (field.interpolateDistance(refined * points[i], &grad) > inlier_d) continue;
      const Eigen::Vector2d n(c * n_base.x() - sn * n_base.y(), sn * n_base.x() + c * n_base.y());
      const Eigen::Vector2d& p = points[i];
      const Eigen::Vector2d dq_dtheta(-sn * p.x() - c * p.y(), c * p.x() - sn * p.y());
      const Eigen::Vector3d J(n.x(), n.y(), n.dot(dq_dtheta));
      normalized += J * J.transpose();
      ++with_normal;
    }
  }
  if (with_normal < options_.min_inliers) {
    result.failure = "too few points on lines (" + std::to_string(with_normal) + ")";
    return result;
  }
  normalized /= with_normal;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(normalized.topLeftCorner<2, 2>());
  result.information = normalized;
  if (eig.eigenvalues()(0) < options_.degeneracy_min_eigenvalue) {
    // Keep the prior along the unconstrained direction.
    result.degenerate = true;
    const Eigen::Vector2d v = eig.eigenvectors().col(0).normalized();
    result.degenerate_direction = v;
    const Eigen::Vector2d t(refined.x, refined.y), t0(prior.x, prior.y);
    const Eigen::Vector2d kept = t - v * v.dot(t - t0);
    refined.x = kept.x();
    refined.y = kept.y();
  }
  result.pose = refined;
  double s = 0.0;
  for (const auto& p : points) {
    const Eigen::Vector2i c = g.worldToCell(refined * p);
    if (g.contains(c.x(), c.y())) s += field.score(c.x(), c.y());
  }
  result.score = s / n;
  result.inlier_fraction = inliers / n;
  result.success = true;
  return result;
}

Pose2D ScanMatcher::RefineOnPoints(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                                   const std::vector<Eigen::Vector2d>& normals, const Pose2D& start) const {
  const double h = options_.refine_huber_m;
  const double max_pair_m = 2.0 * options_.field_resolution_m;
  Pose2D pose = start;
  for (int it = 0; it < options_.point_refine_iterations; ++it) {
    const double c = std::cos(pose.theta), s = std::sin(pose.theta);
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    int pairs = 0;
    for (size_t i = 0; i < points.size(); ++i) {
      if (normals[i].isZero()) continue;
      const Eigen::Vector2d q = pose * points[i];
      const Eigen::Vector2d* m = field.nearestPoint(q, 2);
      if (!m || (q - *m).norm() > max_pair_m) continue;
      const Eigen::Vector2d n(c * normals[i].x() - s * normals[i].y(), s * normals[i].x() + c * normals[i].y());
      const Eigen::Vector2d& p = points[i];
      const Eigen::Vector2d dq_dtheta(-s * p.x() - c * p.y(), c * p.x() - s * p.y());
      const Eigen::Vector3d J(n.x(), n.y(), n.dot(dq_dtheta));
      const double r = n.dot(q - *m);
      const double weight = std::abs(r) <= h ? 1.0 : h / std::abs(r);
      H += weight * J * J.transpose();
      b += weight * J * r;
      ++pairs;
    }
    if (pairs < options_.min_inliers) break;
    H.diagonal() += Eigen::Vector3d::Constant(1e-6);
    const Eigen::Vector3d delta = -H.ldlt().solve(b);
    if (!delta.allFinite()) break;
    pose = {pose.x + delta.x(), pose.y + delta.y(), NormalizeAngle(pose.theta + delta.z())};
    if (delta.head<2>().norm() < 1e-5 && std::abs(delta.z()) < 1e-6) break;
  }
  return pose;
}

Pose2D ScanMatcher::Refine(const LikelihoodField& field, const std::vector<Eigen::Vector2d>& points,
                           const Pose2D& start, int iterations, Eigen::Matrix3d* information,
                           int* inliers) const {
  const double max_d = options_.field_max_distance_m - 1e-6;
  const double h = options_.refine_huber_m;
  Pose2D pose = start;
  auto accumulate = [&](const Pose2D& at, Eigen::Matrix3d* H, Eigen::Vector3d* b, double* cost) {
    H->setZero();
    b->setZero();
    *cost = 0.0;
    int count = 0;
    const double c = std::cos(at.theta), s = std::sin(at.theta);
    for (const auto& p : points) {
      const Eigen::Vector2d q = at * p;
      Eigen::Vector2d grad;
      const double d = field.interpolateDistance(q, &grad);
      if (d >= max_d) continue;
      ++count;
      const Eigen::Vector2d dq_dtheta(-s * p.x() - c * p.y(), c * p.x() - s * p.y());
      const Eigen::Vector3d J(grad.x(), grad.y(), grad.dot(dq_dtheta));
      const double weight = d <= h ? 1.0 : h / d;
      *H += weight * J * J.transpose();
      *b += weight * J * d;
      *cost += d <= h ? 0.5 * d * d : h * (d - 0.5 * h);
    }
    return count;
  };
  Eigen::Matrix3d H;
  Eigen::Vector3d b;
  double cost = 0.0;
  int count = accumulate(pose, &H, &b, &cost);
  double lambda = 1e-3;
  for (int it = 0; it < iterations && count >= 3; ++it) {
    Eigen::Matrix3d A = H;
    A.diagonal() += lambda * H.diagonal() + Eigen::Vector3d::Constant(1e-9);
    const Eigen::Vector3d delta = -A.ldlt().solve(b);
    if (!delta.allFinite()) break;
    const Pose2D trial{pose.x + delta.x(), pose.y + delta.y(), NormalizeAngle(pose.theta + delta.z())};
    Eigen::Matrix3d H2;
    Eigen::Vector3d b2;
    double cost2 = 0.0;
    const int count2 = accumulate(trial, &H2, &b2, &cost2);
    // Compare mean costs (points may leave or enter the inlier set).
    if (count2 >= 3 && cost2 / count2 <= cost / count) {
      pose = trial;
      H = H2;
      b = b2;
      cost = cost2;
      count = count2;
      lambda = std::max(lambda * 0.3, 1e-6);
      if (delta.head<2>().norm() < 1e-5 && std::abs(delta.z()) < 1e-6) break;
    } else {
      lambda *= 10.0;
    }
  }
  *information = H;
  *inliers = count;
  return pose;
}

}  // namespace mapper
}  // namespace coop_explore
