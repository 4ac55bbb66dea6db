#include "row_frame.h"

#include <algorithm>
#include <cmath>

namespace lavender::field::detail {
namespace {

constexpr double kSineStep = 0.01;  // m of x per table entry: arc length error < 1e-7 m

double interpolate(const std::vector<double>& from, const std::vector<double>& to, double at) {
  const auto it = std::upper_bound(from.begin(), from.end(), at);
  const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - from.begin()), 1, from.size() - 1);
  const double t = (at - from[i - 1]) / (from[i] - from[i - 1]);
  return to[i - 1] + t * (to[i] - to[i - 1]);
}

}  // namespace

RowFrame::RowFrame(const RowsSpec& rows)
    : length_(rows.length_m), side_(rows.curvature.direction == "right" ? -1.0 : 1.0) {
  const auto& c = rows.curvature;
  if (c.kind == "arc") {
    kind_ = Kind::kArc;
    radius_ = c.radius_m;
  } else if (c.kind == "sine" && c.amplitude_m > 0) {
    kind_ = Kind::kSine;
    amplitude_ = side_ * c.amplitude_m;
    k_ = 2 * M_PI / c.wavelength_m;
    // Tabulate s(x) until it passes the row length (and a margin for the ends).
    xs_.push_back(0);
    ss_.push_back(0);
    while (ss_.back() < length_ + 2.0) {
      const double x0 = xs_.back(), x1 = x0 + kSineStep, xm = x0 + kSineStep / 2;
      const double slope = amplitude_ * k_ * std::sin(k_ * xm);
      xs_.push_back(x1);
      ss_.push_back(ss_.back() + kSineStep * std::sqrt(1 + slope * slope));
    }
  } else {
    kind_ = Kind::kStraight;
  }
}

double RowFrame::x_of_u(double u) const {
  if (u < 0) return u;  // straight before the start: the slope there is 0
  return interpolate(ss_, xs_, u);
}
double RowFrame::u_of_x(double x) const {
  if (x < 0) return x;
  return interpolate(xs_, ss_, x);
}

Eigen::Vector2d RowFrame::tangent(double u) const {
  switch (kind_) {
    case Kind::kArc: {
      const double a = u / radius_;
      return {std::cos(a), side_ * std::sin(a)};
    }
    case Kind::kSine: {
      const double x = x_of_u(u);
      return Eigen::Vector2d(1, amplitude_ * k_ * std::sin(k_ * x)).normalized();
    }
    case Kind::kStraight:
      break;
  }
  return {1, 0};
}

Eigen::Vector2d RowFrame::point(double u, double v) const {
  const Eigen::Vector2d t = tangent(u);
  const Eigen::Vector2d n(-t.y(), t.x());
  Eigen::Vector2d base;
  switch (kind_) {
    case Kind::kArc: {
      const double a = u / radius_;
      base = {radius_ * std::sin(a), side_ * radius_ * (1 - std::cos(a))};
      break;
    }
    case Kind::kSine: {
      const double x = x_of_u(u);
      base = {x, amplitude_ * (1 - std::cos(k_ * x))};
      break;
    }
    case Kind::kStraight:
      base = {u, 0};
      break;
  }
  return base + v * n;
}

Eigen::Vector2d RowFrame::to_uv(const Eigen::Vector2d& p) const {
  switch (kind_) {
    case Kind::kArc: {
      // The centre of row 0's circle lies at (0, side * R).
      const double dx = p.x(), dy = side_ * radius_ - p.y();
      const double a = std::atan2(dx, side_ * dy);
      return {radius_ * a, side_ * (radius_ - std::hypot(dx, dy))};
    }
    case Kind::kSine: {
      // Newton on the foot point x0 of p on y = A (1 - cos kx): (x0 - px) + (y(x0) - py) y'(x0) = 0.
      double x0 = p.x();
      for (int i = 0; i < 6 && x0 > 0; ++i) {
        const double y = amplitude_ * (1 - std::cos(k_ * x0));
        const double d1 = amplitude_ * k_ * std::sin(k_ * x0);
        const double d2 = amplitude_ * k_ * k_ * std::cos(k_ * x0);
        const double f = (x0 - p.x()) + (y - p.y()) * d1;
        const double df = 1 + d1 * d1 + (y - p.y()) * d2;
        x0 -= f / df;
      }
      if (x0 <= 0) return {p.x(), p.y()};  // before the start row 0 runs straight along y = 0
      const Eigen::Vector2d foot(x0, amplitude_ * (1 - std::cos(k_ * x0)));
      const Eigen::Vector2d t = Eigen::Vector2d(1, amplitude_ * k_ * std::sin(k_ * x0)).normalized();
      const Eigen::Vector2d d = p - foot;
      return {u_of_x(x0) + d.dot(t), t.x() * d.y() - t.y() * d.x()};
    }
    case Kind::kStraight:
      break;
  }
  return p;
}

std::vector<Eigen::Vector2d> RowFrame::line(double v) const {
  // Chord error of a curve of radius rho sampled every h is h^2 / (8 rho).
  int steps = 1;
  if (kind_ == Kind::kArc) {
    steps = static_cast<int>(std::ceil(length_ / std::sqrt(8 * (radius_ - std::abs(v)) * 1e-4)));
  } else if (kind_ == Kind::kSine) {
    const double rho_min = 1.0 / (std::abs(amplitude_) * k_ * k_) - std::abs(v);
    steps = static_cast<int>(std::ceil(length_ / std::sqrt(8 * std::max(rho_min, 0.5) * 1e-4)));
  }
  steps = std::max(steps, 1);
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<std::size_t>(steps) + 1);
  for (int i = 0; i <= steps; ++i) out.push_back(point(length_ * i / steps, v));
  return out;
}

}  // namespace lavender::field::detail
