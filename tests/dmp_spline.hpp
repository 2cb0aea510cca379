#pragma once
// Smooth curves for the synthetic demonstration generators: a uniform cubic B-spline whose
// end control points are tripled, so the curve starts and ends on them at rest (zero first and
// second derivative), and a time warp that keeps the ends fixed.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/frames.hpp"

namespace valvesim::testing {

/// The B-spline through `points` (>= 2) at u in [0, 1].
inline Vec3 ClampedBSpline(const std::vector<Vec3>& points, double u) {
  std::vector<Vec3> q;
  q.push_back(points.front());
  q.push_back(points.front());
  q.insert(q.end(), points.begin(), points.end());
  q.push_back(points.back());
  q.push_back(points.back());
  const int segments = static_cast<int>(q.size()) - 3;
  const double x = std::clamp(u, 0.0, 1.0) * segments;
  const int i = std::min(static_cast<int>(x), segments - 1);
  const double t = x - i, t2 = t * t, t3 = t2 * t;
  const double b0 = (1.0 - t) * (1.0 - t) * (1.0 - t) / 6.0;
  const double b1 = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
  const double b2 = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
  const double b3 = t3 / 6.0;
  const auto k = static_cast<std::size_t>(i);
  return b0 * q[k] + b1 * q[k + 1] + b2 * q[k + 2] + b3 * q[k + 3];
}

/// A monotone warp of [0, 1] onto itself: u + a sin(2 pi u) / (2 pi), |a| < 1.
inline double TimeWarp(double u, double a) { return u + a * std::sin(2.0 * kPi * u) / (2.0 * kPi); }

}  // namespace valvesim::testing
