#pragma once
// Measures of a DMP reproduction against the raw demonstrations, computed here independently
// of the learner's preprocessing (no resampling grid, no smoothing, no rpy averaging): the
// mean demonstration at phase u is the mean of each demonstration at its own time
// t0 + u D_m (positions interpolated linearly, rotations by the geodesic between samples and
// averaged as unit quaternions).
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/demonstration.hpp"
#include "core/dmp.hpp"

namespace valvesim::testing {

/// The sample interval [j, j+1] of d holding time t, and the fraction f within it.
inline void Locate(const Demonstration& d, double t, std::size_t* j, double* f) {
  std::size_t i = 0;
  while (i + 2 < d.t_s.size() && d.t_s[i + 1] < t) ++i;
  *j = i;
  *f = std::clamp((t - d.t_s[i]) / (d.t_s[i + 1] - d.t_s[i]), 0.0, 1.0);
}

/// The mean demonstration position at normalised phase u in [0, 1].
inline Vec3 RawMeanPosition(const std::vector<Demonstration>& demos, double u) {
  Vec3 sum = Vec3::Zero();
  for (const auto& d : demos) {
    std::size_t j = 0;
    double f = 0.0;
    Locate(d, d.t_s.front() + std::clamp(u, 0.0, 1.0) * d.duration_s(), &j, &f);
    sum += (1.0 - f) * d.p_VE_V_m[j] + f * d.p_VE_V_m[j + 1];
  }
  return sum / static_cast<double>(demos.size());
}

/// The mean demonstration orientation at normalised phase u in [0, 1].
inline Eigen::Quaterniond RawMeanRotation(const std::vector<Demonstration>& demos, double u) {
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  Eigen::Quaterniond first;
  for (std::size_t m = 0; m < demos.size(); ++m) {
    const Demonstration& d = demos[m];
    std::size_t j = 0;
    double f = 0.0;
    Locate(d, d.t_s.front() + std::clamp(u, 0.0, 1.0) * d.duration_s(), &j, &f);
    const Eigen::Quaterniond a(RotationFromRpy(d.rpy_VE_rad[j]));
    const Eigen::Quaterniond b(RotationFromRpy(d.rpy_VE_rad[j + 1]));
    Eigen::Quaterniond q = a.slerp(f, b);
    if (m == 0) first = q;
    if (q.dot(first) < 0.0) q.coeffs() = -q.coeffs();
    sum += q.coeffs();
  }
  Eigen::Quaterniond mean;
  mean.coeffs() = sum.normalized();
  return mean;
}

inline double AngleDeg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return RadToDeg(a.angularDistance(b));
}

inline Eigen::Quaterniond PoseRotation(const Vec6& x) {
  return Eigen::Quaterniond(RotationFromRpy(Vec3(x.tail<3>())));
}

struct RawMeasures {
  double size_m = 0.0;      // bounding-box diagonal of the raw mean positions
  double size_deg = 0.0;    // largest angle of the raw mean orientation from its end
  double rms_m = 0.0;       // RMS over [0, T] of |p - raw mean|
  double end_m = 0.0;       // |p(T) - raw mean end|
  double post_m = 0.0;      // max over (T, T + post_s] of |p - raw mean end|
  double rms_deg = 0.0;     // RMS over [0, T] of the angle to the raw mean orientation
  double end_deg = 0.0;     // angle at T to the raw mean end orientation
  double post_deg = 0.0;    // max over (T, T + post_s] of the angle to it
  std::vector<Vec6> poses;  // the rollout's poses over [0, T], every dt
};

/// Rolls `model` out from its start at rest with steps of dt_s, landing exactly on T, and on
/// for post_s; measures it against the raw demonstrations.
inline RawMeasures MeasureAgainstDemos(const DmpModel& model,
                                       const std::vector<Demonstration>& demos, double dt_s,
                                       double post_s) {
  RawMeasures r;
  const double T = model.duration_s;
  Vec3 lo = RawMeanPosition(demos, 0.0), hi = lo;
  const Eigen::Quaterniond q_end = RawMeanRotation(demos, 1.0);
  for (int k = 0; k <= 1000; ++k) {
    const Vec3 p = RawMeanPosition(demos, k / 1000.0);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    r.size_deg = std::max(r.size_deg, AngleDeg(RawMeanRotation(demos, k / 1000.0), q_end));
  }
  r.size_m = (hi - lo).norm();
  DmpReproducer rep(model);
  rep.Reset(model.start);
  auto measure = [&](const DmpStep& s) {
    const double u = s.tau_s / T;
    const double e = (s.x.head<3>() - RawMeanPosition(demos, u)).norm();
    const double a = AngleDeg(PoseRotation(s.x), RawMeanRotation(demos, u));
    r.rms_m += e * e;
    r.rms_deg += a * a;
    r.poses.push_back(s.x);
  };
  measure(rep.state());
  while (rep.state().t_s < T) {
    const double left = T - rep.state().t_s;
    measure(rep.Step(left < dt_s * (1.0 + 1e-9) ? left : dt_s, nullptr));
  }
  r.rms_m = std::sqrt(r.rms_m / static_cast<double>(r.poses.size()));
  r.rms_deg = std::sqrt(r.rms_deg / static_cast<double>(r.poses.size()));
  const Vec3 p_end = RawMeanPosition(demos, 1.0);
  r.end_m = (rep.state().x.head<3>() - p_end).norm();
  r.end_deg = AngleDeg(PoseRotation(rep.state().x), q_end);
  while (rep.state().t_s < T + post_s) {
    const DmpStep& s = rep.Step(dt_s, nullptr);
    r.post_m = std::max(r.post_m, (s.x.head<3>() - p_end).norm());
    r.post_deg = std::max(r.post_deg, AngleDeg(PoseRotation(s.x), q_end));
  }
  return r;
}

}  // namespace valvesim::testing
