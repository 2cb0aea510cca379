#pragma once
// Seeded synthetic demonstrations for the DMP tests and benchmark: noisy variants of a smooth
// (minimum-jerk) approach of E to the valve frame's origin, with a sideways bulge, a roll and
// pitch change, and a yaw that crosses +-pi (stored wrapped into (-pi, pi], as a recorder
// would). One variant starts a whole turn away in yaw to exercise the alignment.
#include <cmath>
#include <string>
#include <vector>

#include "core/demonstration.hpp"
#include "core/rng.hpp"

namespace valvesim::testing {

struct SyntheticDemoOptions {
  int count = 5;
  int samples = 400;  // per demonstration
  double mean_duration_s = 20.0;
  double duration_spread_s = 2.0;  // durations uniform in mean +- spread
  double start_spread_m = 0.02;    // per-variant start offset
  double bulge_spread_m = 0.02;    // per-variant path bulge
  double end_spread_m = 0.001;     // per-variant end offset (the pilot stops near the goal)
  double noise_m = 0.0003;         // white measurement noise on positions
  double noise_rad = 0.001;        // ... and on angles
  bool time_jitter = true;         // uneven sample times
  std::uint64_t seed = 42;
};

inline double MinJerk(double u) { return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u); }

/// The noise-free pose of variant parameters at normalised time u in [0, 1] (rpy unwrapped).
inline void SyntheticPose(double u, const Vec3& start, const Vec3& bulge, const Vec3& end, Vec3* p,
                          Vec3* rpy) {
  const double s = MinJerk(u);
  *p = (1.0 - s) * start + s * end + std::sin(kPi * s) * bulge;
  *rpy = Vec3(0.3 * (1.0 - s), -0.25 * (1.0 - s) + 0.05 * std::sin(kPi * s), 2.8 + 0.8 * s);
}

inline std::vector<Demonstration> SyntheticDemos(const SyntheticDemoOptions& o = {}) {
  Rng rng(o.seed, "synthetic_demos");
  std::vector<Demonstration> demos;
  for (int m = 0; m < o.count; ++m) {
    const double D = o.mean_duration_s + rng.Uniform(-o.duration_spread_s, o.duration_spread_s);
    auto spread = [&](double s) {
      return Vec3(rng.Normal(0, s), rng.Normal(0, s), rng.Normal(0, s));
    };
    const Vec3 start = Vec3(0.25, -0.15, -0.45) + spread(o.start_spread_m);
    const Vec3 bulge = Vec3(0.06, 0.04, 0.0) + spread(o.bulge_spread_m);
    const Vec3 end = spread(o.end_spread_m);
    Demonstration d;
    d.source = "synthetic " + std::to_string(m);
    const double t0 = 3.0 * m;  // any origin
    for (int k = 0; k < o.samples; ++k) {
      double u = static_cast<double>(k) / (o.samples - 1);
      if (o.time_jitter && k > 0 && k < o.samples - 1)
        u += rng.Uniform(-0.3, 0.3) / (o.samples - 1);
      Vec3 p, rpy;
      SyntheticPose(u, start, bulge, end, &p, &rpy);
      for (int a = 0; a < 3; ++a) {
        p[a] += rng.Normal(0.0, o.noise_m);
        rpy[a] = WrapAngle(rpy[a] + rng.Normal(0.0, o.noise_rad));
      }
      if (m == 1) rpy.z() -= 2.0 * kPi;  // a whole turn off, still a valid recording
      d.t_s.push_back(t0 + u * D);
      d.p_VE_V_m.push_back(p);
      d.rpy_VE_rad.push_back(rpy);
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

}  // namespace valvesim::testing
