#include "lavender/geometry/pose.h"

#include <cmath>
#include <numbers>

namespace lavender::geometry {

double wrap_angle(double a) {
  constexpr double kTwoPi = 2 * std::numbers::pi;
  a = std::fmod(a, kTwoPi);
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

}  // namespace lavender::geometry
