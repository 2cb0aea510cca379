#pragma once
// Handwriting-like 2-D demonstrations, in the spirit of the public handwriting data sets
// (letters traced on a tablet, all ending at the origin): a few shapes, each written 7 times
// with a different hand: control points moved, the whole letter scaled and turned a little,
// a different speed profile and duration, uneven sampling and digitiser noise. The letter
// lies in the x-y plane of V; z and the orientation stay put (up to noise).
#include <string>
#include <vector>

#include "core/demonstration.hpp"
#include "core/rng.hpp"
#include "dmp_spline.hpp"

namespace valvesim::testing {

struct HandwritingShape {
  std::string name;
  std::vector<Vec3> points;  // control points in a unit box, the last one the origin
  double duration_s;         // typical duration of one tracing
};

/// The shapes: S, C, a spiral, W, a loop (crossing itself) and J.
inline std::vector<HandwritingShape> HandwritingShapes() {
  auto P = [](std::initializer_list<std::pair<double, double>> xy) {
    std::vector<Vec3> out;
    for (const auto& [x, y] : xy) out.emplace_back(x, y, 0.0);
    return out;
  };
  return {
      {"S",
       P({{0.4, 1.0},
          {-0.3, 0.95},
          {-0.45, 0.7},
          {0.3, 0.5},
          {0.45, 0.25},
          {-0.1, 0.02},
          {0.0, 0.0}}),
       4.0},
      {"C", P({{0.5, 0.9}, {-0.1, 1.0}, {-0.5, 0.6}, {-0.45, 0.15}, {-0.1, -0.05}, {0.0, 0.0}}),
       3.0},
      {"spiral",
       P({{1.0, 0.0},
          {0.7, 0.8},
          {-0.5, 0.6},
          {-0.6, -0.3},
          {0.2, -0.4},
          {0.3, 0.1},
          {0.05, 0.15},
          {0.0, 0.0}}),
       8.0},
      {"W",
       P({{-0.8, 0.8},
          {-0.6, 0.0},
          {-0.4, -0.1},
          {-0.2, 0.6},
          {0.0, 0.7},
          {0.2, 0.0},
          {0.35, -0.1},
          {0.0, 0.0}}),
       6.0},
      {"loop",
       P({{-0.7, 0.2}, {0.2, 0.1}, {0.5, 0.6}, {0.1, 0.9}, {-0.2, 0.5}, {0.1, -0.1}, {0.0, 0.0}}),
       5.0},
      {"J",
       P({{0.3, 1.0}, {0.3, 0.6}, {0.3, 0.2}, {0.1, -0.1}, {-0.3, -0.1}, {-0.3, 0.1}, {0.0, 0.0}}),
       3.5},
  };
}

struct HandwritingOptions {
  int count = 7;                // tracings of the shape
  double size_m = 0.1;          // the unit box's side, m
  double duration_scale = 1.0;  // multiplies the shape's duration
  double rate_hz = 100.0;       // mean sampling rate
  double point_jitter = 0.03;   // control point jitter, fraction of the size
  double noise = 0.001;         // digitiser noise, fraction of the size
  std::uint64_t seed = 7;
};

/// `o.count` tracings of `shape`, seeded.
inline std::vector<Demonstration> HandwritingDemos(const HandwritingShape& shape,
                                                   const HandwritingOptions& o = {}) {
  Rng rng(o.seed, "handwriting/" + shape.name);
  const Vec3 rpy(0.2, -0.1, 0.5);  // the pen's fixed orientation
  std::vector<Demonstration> demos;
  for (int m = 0; m < o.count; ++m) {
    std::vector<Vec3> pts = shape.points;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      pts[i] += Vec3(rng.Normal(0, o.point_jitter), rng.Normal(0, o.point_jitter), 0.0);
    }
    const double scale = o.size_m * (1.0 + rng.Normal(0.0, 0.03));
    const double turn = DegToRad(rng.Normal(0.0, 3.0));
    const Mat3 R = Eigen::AngleAxisd(turn, Vec3::UnitZ()).toRotationMatrix();
    const double D = o.duration_scale * shape.duration_s * rng.Uniform(0.85, 1.15);
    const double warp = rng.Uniform(-0.3, 0.3);
    const int samples = std::max(30, static_cast<int>(D * o.rate_hz));
    Demonstration d;
    d.source = shape.name + " " + std::to_string(m);
    for (int k = 0; k < samples; ++k) {
      double u = static_cast<double>(k) / (samples - 1);
      if (k > 0 && k < samples - 1) u += rng.Uniform(-0.3, 0.3) / (samples - 1);
      Vec3 p = scale * (R * ClampedBSpline(pts, TimeWarp(u, warp)));
      for (int a = 0; a < 3; ++a) p[a] += rng.Normal(0.0, o.noise * o.size_m);
      d.t_s.push_back(u * D);
      d.p_VE_V_m.push_back(p);
      d.rpy_VE_rad.push_back(rpy +
                             Vec3(rng.Normal(0, 1e-3), rng.Normal(0, 1e-3), rng.Normal(0, 1e-3)));
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

}  // namespace valvesim::testing
