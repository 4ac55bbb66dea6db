// Curvilinear coordinates of a field (internal to the generator): u is arc
// length along row 0's line, v the offset to its left. Every row is the line
// v = r * pitch and every corridor centerline v = (r + 0.5) * pitch, so rows
// are exact parallel offsets and centerlines lie exactly midway.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "lavender/field/spec.h"

namespace lavender::field::detail {

class RowFrame {
 public:
  explicit RowFrame(const RowsSpec& rows);

  double length() const { return length_; }
  // The world point at (u, v).
  Eigen::Vector2d point(double u, double v) const;
  // Unit direction of the rows at u.
  Eigen::Vector2d tangent(double u) const;
  // (u, v) of a world point near the field (u runs past [0, length] off the ends).
  Eigen::Vector2d to_uv(const Eigen::Vector2d& p) const;
  // Points of the line v = const, from u = 0 to u = length, dense enough
  // that chords stay within 0.1 mm of the curve.
  std::vector<Eigen::Vector2d> line(double v) const;

 private:
  enum class Kind { kStraight, kArc, kSine } kind_;
  double length_;
  double side_;          // +1 curving left, -1 right
  double radius_ = 0;    // arc
  double amplitude_ = 0; // sine, signed by side
  double k_ = 0;         // sine: 2 pi / wavelength
  // sine: row 0 is parametrised by x; these tabulate arc length against x.
  std::vector<double> xs_, ss_;
  double x_of_u(double u) const;
  double u_of_x(double x) const;
};

}  // namespace lavender::field::detail
