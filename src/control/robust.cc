#include "lavender/control/robust.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace lavender::control {
namespace {

// Every second pixel of every second row: 12,544 of a 224 x 224 frame, far
// more than the ~50 edge bins need, at a quarter of the cost.
constexpr int kPixelStride = 2;

// Each side remembers at most this many edges: about 200 frames' worth,
// twice what 1 m behind the base to the band's end holds at 0.5 m/s.
constexpr std::size_t kMaxRememberedEdges = 6000;

// Lines are held by their offset this far ahead of the base, in the middle
// of the stretch the camera sees, where a fit's offset is surest.
constexpr double kReferenceM = 1.5;

enum Side { kLeft = 0, kRight = 1 };

// A crop point of one side: where it is, and how far in from the centre line.
struct EdgeSample {
  double x = 0;
  double y = 0;
  double inset = std::numeric_limits<double>::infinity();  // |y - centre line|
};

// The crop points of one side in one distance bin. Its edge is the point at
// the edge_quantile of their insets (at least edge_min_points of them), so
// that stray pixels nearer the centre (mask noise, a weed taken for crop)
// do not move it, however big or small the plants.
class BinEdge {
 public:
  void offer(const EdgeSample& e) { points_.push_back(e); }
  std::optional<EdgeSample> edge(double quantile, int min_points) {
    if (static_cast<int>(points_.size()) < min_points) return std::nullopt;
    const auto at = points_.begin() + static_cast<std::ptrdiff_t>(quantile * (points_.size() - 1));
    std::nth_element(points_.begin(), at, points_.end(),
                     [](const EdgeSample& a, const EdgeSample& b) { return a.inset < b.inset; });
    return *at;
  }

 private:
  std::vector<EdgeSample> points_;
};

struct Fit {
  double y_at_reference = 0;
  double slope = 0;
};

// The median of `values` (not empty), reordering them.
double median(std::vector<double>& values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// A Theil-Sen line y = c + slope * (x - x0) through the samples whose `keep`
// is set: the median of the slopes between samples of different bins, then
// the median offset. Up to about three in ten samples may be wrong (a hole's
// bins, whose edges lie on the far side of the neighbouring plants) without
// turning it, where least squares follows them.
std::optional<Fit> fit_line(const std::vector<EdgeSample>& samples, const std::vector<bool>& keep, double x0,
                            const RobustParams& p) {
  std::vector<const EdgeSample*> in;
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (!keep[k]) continue;
    in.push_back(&samples[k]);
    x_min = std::min(x_min, samples[k].x);
    x_max = std::max(x_max, samples[k].x);
  }
  if (static_cast<int>(in.size()) < p.min_bins || x_max - x_min < p.min_span_m) return std::nullopt;
  std::vector<double> slopes;
  for (std::size_t i = 0; i < in.size(); ++i) {
    for (std::size_t j = i + 1; j < in.size(); ++j) {
      const double dx = in[j]->x - in[i]->x;
      if (std::abs(dx) >= 0.5 * p.bin_m) slopes.push_back((in[j]->y - in[i]->y) / dx);
    }
  }
  if (slopes.empty()) return std::nullopt;
  const double slope = median(slopes);
  std::vector<double> offsets;
  for (const EdgeSample* e : in) offsets.push_back(e->y - slope * (e->x - x0));
  return Fit{median(offsets), slope};
}

// A side's line: a first fit, then again without the samples farther than
// trim_m from it. `kept` (if given) receives the samples of the second fit.
std::optional<Fit> fit_side(const std::vector<EdgeSample>& samples, const RobustParams& p,
                            std::vector<EdgeSample>* kept = nullptr) {
  std::vector<bool> keep(samples.size(), true);
  const auto first = fit_line(samples, keep, kReferenceM, p);
  if (!first) return std::nullopt;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double predicted = first->y_at_reference + first->slope * (samples[k].x - kReferenceM);
    keep[k] = std::abs(samples[k].y - predicted) <= p.trim_m;
  }
  const auto fit = fit_line(samples, keep, kReferenceM, p);
  if (fit && kept) {
    kept->clear();
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (keep[k]) kept->push_back(samples[k]);
    }
  }
  return fit;
}

// A side's line over a long stretch (this frame's edges and the remembered
// ones, from behind the base to the band's end): its edges' points kept by
// the straight fit get a parabola y = a + b (x - x0) + c (x - x0)^2 by least
// squares, and the line is its tangent at the reference. A straight line
// through a curved row's 4 m is off its tangent by up to the sagitta (0.05 m
// at a 40 m radius); the parabola's tangent is not.
std::optional<Fit> fit_long_side(const std::vector<EdgeSample>& binned, const RobustParams& p) {
  std::vector<EdgeSample> kept;
  const auto line = fit_side(binned, p, &kept);
  if (!line || static_cast<int>(kept.size()) < std::max(4, p.min_bins)) return line;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const EdgeSample& e : kept) {
    const double u = e.x - kReferenceM;
    const Eigen::Vector3d row(1, u, u * u);
    A += row * row.transpose();
    rhs += row * e.y;
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  if (ldlt.info() != Eigen::Success || !(std::abs(ldlt.vectorD().minCoeff()) > 1e-9)) return line;
  const Eigen::Vector3d abc = ldlt.solve(rhs);
  if (!abc.allFinite()) return line;
  return Fit{abc[0], abc[1]};
}

// One point per distance bin from many edges of one side (this frame's and
// the remembered ones, which see the same plants again): the median of each
// bin's offsets and distances, so that a bin seen in many frames counts once.
std::vector<EdgeSample> bin_medians(const std::vector<EdgeSample>& edges, double from_m, const RobustParams& p) {
  std::vector<std::vector<double>> ys, xs;
  for (const EdgeSample& e : edges) {
    const auto bin = static_cast<std::size_t>(std::max(0.0, std::floor((e.x - from_m) / p.bin_m)));
    if (bin >= ys.size()) {
      ys.resize(bin + 1);
      xs.resize(bin + 1);
    }
    ys[bin].push_back(e.y);
    xs[bin].push_back(e.x);
  }
  std::vector<EdgeSample> out;
  for (std::size_t b = 0; b < ys.size(); ++b) {
    if (!ys[b].empty()) out.push_back({median(xs[b]), median(ys[b])});
  }
  return out;
}

double clamp_abs(double value, double limit) { return std::clamp(value, -limit, limit); }

// The share of v_max to drive at while the robot heads away from the centre
// line by more than slow_heading_deg off the rows' direction: in
// proportion, so that the same yaw rate turns it on a tighter arc (a start
// heading towards the nearer row turns away before reaching it). Heading
// towards the centre it keeps its speed: a tighter arc there only swings
// its rear into the nearer row. Tracking stays within that heading.
double speed_share(const RowEstimate& row, const RobustParams& p) {
  // The centre lies left (lateral > 0) and the rows turn left relative to
  // the robot (heading > 0): the robot heads right, away from it.
  const bool heading_away = row.lateral_m * row.heading_rad > 0;
  const double slow_from = p.slow_heading_deg * std::numbers::pi / 180;
  if (!heading_away || std::abs(row.heading_rad) <= slow_from) return 1.0;
  return slow_from / std::abs(row.heading_rad);
}

// The crop back-projected into the base frame (x ahead, y left): the points
// at least min_height_m above the ground and from 0 to range_m ahead.
std::vector<Eigen::Vector2d> crop_points(const cv::Mat& mask, const cv::Mat& depth_m, const CameraGeometry& camera,
                                         double range_m, const RobustParams& p) {
  std::vector<Eigen::Vector2d> points;
  const Eigen::Matrix3d R = camera.base_from_camera.linear();
  const Eigen::Vector3d t = camera.base_from_camera.translation();
  for (int i = 0; i < mask.rows; i += kPixelStride) {
    const auto* m = mask.ptr<std::uint8_t>(i);
    const auto* d = depth_m.ptr<float>(i);
    const double zc_per_depth = -(i + 0.5 - camera.cy) / camera.fy;
    for (int j = 0; j < mask.cols; j += kPixelStride) {
      if (m[j] == 0 || !(d[j] > 0.0f)) continue;
      const double xc = d[j];
      const Eigen::Vector3d in_base = R * Eigen::Vector3d(xc, -(j + 0.5 - camera.cx) / camera.fx * xc,
                                                          zc_per_depth * xc) + t;
      if (in_base.z() < p.min_height_m || in_base.x() < 0 || in_base.x() >= range_m) continue;
      points.emplace_back(in_base.x(), in_base.y());
    }
  }
  return points;
}

// Each side's edge line: the points' edge per distance bin on either side of
// `line`, out to `reach` from it, and a line through each side's edges
// (nullopt for a side without enough of them).
std::array<std::optional<Fit>, 2> fit_sides(const std::vector<Eigen::Vector2d>& points, double range_m,
                                            const CentreLine& line, double reach, const RobustParams& p,
                                            std::array<std::vector<EdgeSample>, 2>& kept) {
  const int bins = std::max(1, static_cast<int>(std::ceil(range_m / p.bin_m)));
  std::array<std::vector<BinEdge>, 2> edge{std::vector<BinEdge>(bins), std::vector<BinEdge>(bins)};
  for (const Eigen::Vector2d& q : points) {
    const double offset = q.y() - (line.y_at_reference_m + line.slope * (q.x() - kReferenceM));
    const double inset = std::abs(offset);
    if (inset > reach) continue;
    const int bin = std::min(bins - 1, static_cast<int>(q.x() / p.bin_m));
    edge[offset > 0 ? kLeft : kRight][bin].offer({q.x(), q.y(), inset});
  }
  std::array<std::optional<Fit>, 2> side;
  for (int s : {kLeft, kRight}) {
    std::vector<EdgeSample> found;
    for (BinEdge& bin : edge[s]) {
      if (const auto e = bin.edge(p.edge_quantile, p.edge_min_points)) found.push_back(*e);
    }
    side[s] = fit_side(found, p, &kept[s]);
  }
  return side;
}

// The value at `quantile` of `values` (not empty), reordering them.
double quantile_of(std::vector<double>& values, double quantile) {
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(quantile * (values.size() - 1));
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

// The corridor at the start, before any line is known: the robot stands in
// it but may head towards a row, and a line straight ahead would then cut
// that row and put it on the wrong side. Seen along the rows' direction the
// crop, projected across it, leaves its widest free gap around the robot (a
// row projects to a sharp edge); along any other direction each row smears
// into the gap. The line is that gap's middle along that direction; nullopt
// while the crop does not bound a gap on both sides.
struct Corridor {
  CentreLine line;
  double half_width_m = 0;  // half the gap, across the rows
};
std::optional<Corridor> find_corridor(const std::vector<Eigen::Vector2d>& points, const RobustParams& p) {
  // The innermost few points bound the gap, not the very innermost (mask noise).
  constexpr double kGapQuantile = 0.02;
  constexpr double kSlopeStep = 0.01;
  const double max_slope = std::tan(p.start_max_heading_deg * std::numbers::pi / 180);
  std::optional<Corridor> best;
  double widest = 0;
  std::array<std::vector<double>, 2> inset;
  for (double slope = -max_slope; slope <= max_slope + 1e-9; slope += kSlopeStep) {
    inset[kLeft].clear();
    inset[kRight].clear();
    // Offsets across the line of this direction through the robot (x = y = 0).
    for (const Eigen::Vector2d& q : points) {
      const double offset = q.y() - slope * q.x();
      inset[offset > 0 ? kLeft : kRight].push_back(std::abs(offset));
    }
    if (static_cast<int>(std::min(inset[kLeft].size(), inset[kRight].size())) < p.edge_min_points) continue;
    const double left = quantile_of(inset[kLeft], kGapQuantile), right = quantile_of(inset[kRight], kGapQuantile);
    const double width = (left + right) / std::hypot(1.0, slope);  // across the rows, not along y
    if (width > widest) {
      widest = width;
      best = Corridor{{slope * kReferenceM + 0.5 * (left - right), slope}, 0.5 * width};
    }
  }
  return best;
}

}  // namespace

void RobustRowController::forget_edges() {
  for (auto& side : memory_) side.clear();
}

RobustRowController::RobustRowController(const ControllerParams& params, const CameraGeometry& camera)
    : params_(params), camera_(camera) {
  if (!(camera.fx > 0) || !(camera.fy > 0)) {
    throw std::invalid_argument("RobustRowController: the camera's focal lengths must be > 0");
  }
}

// The near band's reach ahead: at least band_span_m of row beyond where the
// camera's view first takes in an inner edge at the half-width (learned,
// else the largest looked for), so that wide rows are seen on both sides.
double RobustRowController::band_range_m() const {
  const RobustParams& p = params_.robust;
  const double half_width = width_known_ ? half_width_m_ : p.max_half_width_m;
  // Where the horizontal field of view (tan = cx / fx) is half_width wide.
  const double edge_enters_view = camera_.base_from_camera.translation().x() + half_width * camera_.fx / camera_.cx;
  return std::max(p.range_m, edge_enters_view + p.band_span_m);
}

// The centre line is fixed in the field: re-express it in the base frame
// after the motion the odometry measured since the last frame.
void RobustRowController::move_by(const geometry::Pose2& odometry) {
  if (!odometry_) {
    odometry_ = odometry;
    return;
  }
  const geometry::Pose2& from = *odometry_;
  const double c0 = std::cos(from.yaw), s0 = std::sin(from.yaw);
  const double dx_world = odometry.x - from.x, dy_world = odometry.y - from.y;
  // The motion in the previous base frame.
  const double dx = c0 * dx_world + s0 * dy_world;
  const double dy = -s0 * dx_world + c0 * dy_world;
  // A skid-steer's wheels overstate its turns (the skid: about twice, with
  // wheel_separation_multiplier 1), and a line turned too far each frame
  // steers the robot into more turning. While the rows are in view the fit
  // gives the direction; the wheels' turn is used only to carry the line
  // through frames without them.
  const double wheels_turn = geometry::wrap_angle(odometry.yaw - from.yaw);
  const double dyaw = seen_last_frame_ ? 0.0 : wheels_turn;
  const double turn = params_.robust.odometry_turn_share * wheels_turn;
  odometry_ = odometry;  // `from` refers to it: last use above
  unseen_m_ += std::hypot(dx, dy);

  // Two points of the line, moved into the new base frame, give the new line.
  const double L = kReferenceM;
  const double c = std::cos(dyaw), s = std::sin(dyaw);
  auto to_new = [&](double x, double y) {
    const double px = x - dx, py = y - dy;
    return std::array<double, 2>{c * px + s * py, -s * px + c * py};
  };
  // Remembered edges move with the field, turned by the share of the
  // wheels' turn the robot makes; those now farther behind than
  // edge_memory_m are forgotten.
  const double cm = std::cos(turn), sm = std::sin(turn);
  for (auto& side : memory_) {
    std::vector<RememberedEdge> kept;
    for (const RememberedEdge& e : side) {
      const double px = e.x - dx, py = e.y - dy;
      const RememberedEdge moved{cm * px + sm * py, -sm * px + cm * py};
      if (moved.x >= -params_.robust.edge_memory_m) kept.push_back(moved);
    }
    side = std::move(kept);
  }
  const auto a = to_new(L, line_.y_at_reference_m);
  const auto b = to_new(L + 1.0, line_.y_at_reference_m + line_.slope);
  if (std::abs(b[0] - a[0]) < 1e-9) return;  // a quarter turn between frames: keep the line
  line_.slope = (b[1] - a[1]) / (b[0] - a[0]);
  line_.y_at_reference_m = a[1] + line_.slope * (L - a[0]);
}

Decision RobustRowController::step(const cv::Mat& mask, const cv::Mat& depth_m,
                                   const std::optional<geometry::Pose2>& odometry) {
  if (mask.type() != CV_8UC1 || depth_m.type() != CV_32FC1 || mask.size() != depth_m.size()) {
    throw std::invalid_argument("RobustRowController::step: needs a CV_8U mask and a CV_32F depth of one size");
  }
  const RobustParams& p = params_.robust;
  if (odometry) move_by(*odometry);

  // 1-3. Each side's edge line, relative to the centre line carried over
  // from the last frame; until the width is known, relative to the corridor
  // found around the robot (start-up).
  const bool tracking = width_known_;
  const double range = band_range_m();
  const std::vector<Eigen::Vector2d> points = crop_points(mask, depth_m, camera_, range, p);
  const double reach = tracking ? half_width_m_ + p.side_margin_m : p.max_half_width_m;
  std::array<std::optional<Fit>, 2> side;
  std::array<std::vector<EdgeSample>, 2> edges;  // each side's edges of its fit, this frame
  if (!tracking) {
    // The corridor found stands only if a side fits along it.
    if (const auto corridor = find_corridor(points, p)) {
      side = fit_sides(points, range, corridor->line, reach, p, edges);
      if (side[kLeft] || side[kRight]) {
        line_ = corridor->line;
        half_width_m_ = corridor->half_width_m;  // reported until both sides give it
      }
    }
  }
  if (!side[kLeft] && !side[kRight]) side = fit_sides(points, range, line_, reach, p, edges);

  // A side far from where the last line put it (a fit to the wrong plants,
  // a row seen through a hole) is no measurement.
  auto within_gate = [&](int s, const Fit& fit) {
    if (!width_known_) return true;
    const double predicted = line_.y_at_reference_m + (s == kLeft ? half_width_m_ : -half_width_m_);
    // Outward only: an edge nearer the centre is plants or a weed nearer.
    const double outward = s == kLeft ? fit.y_at_reference - predicted : predicted - fit.y_at_reference;
    return outward <= p.gate_m && std::abs(fit.slope - line_.slope) <= p.gate_slope;
  };
  for (int s : {kLeft, kRight}) {
    if (side[s] && !within_gate(s, *side[s])) side[s].reset();
  }

  // 4. Both sides: the centre between them, unless they disagree in
  // direction (one is a fit to the wrong plants: the one turned most from the
  // last line is dropped) or they are suddenly wider apart (a hole on one
  // side, the next row seen through it: the side that moved most is
  // dropped). Narrower is followed: the plants or a weed stand nearer, and
  // the free corridor's centre keeps the robot off them.
  if (side[kLeft] && side[kRight] && std::abs(side[kLeft]->slope - side[kRight]->slope) > 2 * p.gate_slope) {
    const bool left_worse = std::abs(side[kLeft]->slope - line_.slope) > std::abs(side[kRight]->slope - line_.slope);
    side[left_worse ? kLeft : kRight].reset();
  }
  if (side[kLeft] && side[kRight]) {
    const double width = 0.5 * (side[kLeft]->y_at_reference - side[kRight]->y_at_reference);
    if (!width_known_) {
      half_width_m_ = width;
      width_known_ = true;
    } else if (width - half_width_m_ > p.width_jump_m) {
      const double left_moved = std::abs(side[kLeft]->y_at_reference - (line_.y_at_reference_m + half_width_m_));
      const double right_moved = std::abs(side[kRight]->y_at_reference - (line_.y_at_reference_m - half_width_m_));
      side[left_moved > right_moved ? kLeft : kRight].reset();
    } else {
      half_width_m_ += p.width_smoothing * (width - half_width_m_);
    }
  }
  // 5. On wide corridors the sides fitted this frame are fitted again
  // together with the edges remembered from earlier frames: the plants
  // passed, now beside the base and out of view, and other views of those
  // ahead. A side not fitted this frame (a hole, the row's end leaving the
  // view) is fitted from its remembered edges alone while they span enough.
  if (!odometry) forget_edges();  // no motion measured: remembered edges could be anywhere
  const std::array<bool, 2> fitted_now{side[kLeft].has_value(), side[kRight].has_value()};
  // Narrow corridors are seen from near the base, and there the network's
  // masks made the remembered edges cost more than they gave.
  const bool use_memory = width_known_ && half_width_m_ >= p.memory_min_half_width_m;
  for (int s : {kLeft, kRight}) {
    if (!use_memory || memory_[s].empty()) continue;
    std::vector<EdgeSample> all;
    for (const RememberedEdge& e : memory_[s]) all.push_back({e.x, e.y});
    if (side[s]) {
      all.insert(all.end(), edges[s].begin(), edges[s].end());
      if (const auto refined = fit_long_side(bin_medians(all, -p.edge_memory_m, p), p)) side[s] = refined;
    } else {
      const auto remembered = fit_long_side(bin_medians(all, -p.edge_memory_m, p), p);
      if (remembered && within_gate(s, *remembered)) side[s] = remembered;
    }
  }
  if (odometry && p.edge_memory_m > 0) {
    for (int s : {kLeft, kRight}) {
      if (!fitted_now[s]) continue;
      for (const EdgeSample& e : edges[s]) memory_[s].push_back({e.x, e.y});
      // A robot standing still forgets nothing by distance: the oldest go.
      if (memory_[s].size() > kMaxRememberedEdges) {
        memory_[s].erase(memory_[s].begin(), memory_[s].end() - static_cast<std::ptrdiff_t>(kMaxRememberedEdges));
      }
    }
  }

  std::optional<CentreLine> measured;
  if (side[kLeft] && side[kRight]) {
    measured = {0.5 * (side[kLeft]->y_at_reference + side[kRight]->y_at_reference),
                0.5 * (side[kLeft]->slope + side[kRight]->slope)};
  } else if (side[kLeft] || side[kRight]) {
    // One side: the centre lies the learned half-width from it. Before any
    // width was learned it gives only the direction, and the centre stays
    // where the start-up put it (an assumed width would move it to the
    // wrong place on rows wider or narrower than assumed).
    const Fit& one = side[kLeft] ? *side[kLeft] : *side[kRight];
    const double towards_centre = side[kLeft] ? -half_width_m_ : half_width_m_;
    measured = {width_known_ ? one.y_at_reference + towards_centre : line_.y_at_reference_m, one.slope};
  }
  if (measured) {
    // The offset where the data is, as measured; the direction, noisier
    // (a short fit's slope), blended into the last one once tracking. At the
    // start it is taken as fitted: a robot started heading towards a row
    // has no last direction worth keeping.
    const double slope = tracking ? line_.slope + p.heading_smoothing * (measured->slope - line_.slope) : measured->slope;
    line_ = {measured->y_at_reference_m, slope};
  }
  // The row counts as seen only where this frame fitted a side: remembered
  // edges carry the line, not the row's end.
  const bool seen = fitted_now[kLeft] || fitted_now[kRight];
  seen_last_frame_ = measured.has_value();
  if (seen) {
    seen_once_ = true;
    unseen_m_ = 0;
  }

  Decision out;
  if (!seen_once_) return out;  // no row yet: stop, and the monitors judge
  out.row = RowEstimate{.lateral_m = line_.y_at_reference_m - line_.slope * kReferenceM,
                        .heading_rad = std::atan(line_.slope),
                        .half_width_m = half_width_m_,
                        .left_seen = fitted_now[kLeft],
                        .right_seen = fitted_now[kRight],
                        .unseen_m = unseen_m_};

  // 6. End of row only when the rows have stayed out of sight over
  // end_confirm_m of travel; until then, on along the remembered line.
  out.end_of_row = !seen && unseen_m_ >= p.end_confirm_m;
  if (out.end_of_row) {
    forget_edges();
    omega_ = 0;
    return out;
  }

  // 7. Pure pursuit to the centre line's point lookahead_m ahead: the arc
  // through it tangent to the robot's heading has curvature 2 y / (L^2 + y^2),
  // the yaw rate that follows it at v_max; slower when heading off the rows.
  const double L = p.lookahead_m, y = line_.y_at_reference_m + line_.slope * (L - kReferenceM);
  const double curvature = 2.0 * y / (L * L + y * y);
  const double target = clamp_abs(p.turn_gain * params_.v_max * curvature, params_.omega_max);
  omega_ += clamp_abs(target - omega_, p.omega_step_radps);
  out.command = {params_.v_max * speed_share(*out.row, p), omega_};
  return out;
}

}  // namespace lavender::control
