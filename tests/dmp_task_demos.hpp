#pragma once
// 6-D pose demonstrations of everyday manipulation tasks (pour, turn through yaw +-180 deg,
// tilt to within a few degrees of gimbal lock, screw by 240 deg, pick and place, wipe), 9
// demonstrations each, as a user might record them with a tracker: the position follows key
// points, the orientation key rotations (as rotation vectors relative to the end
// orientation, so a rotation past 180 deg is expressible), each demonstration with its own
// jitter of the keys, speed profile, duration, sampling and sensor noise. Orientations are
// stored as a recorder writes them: rpy wrapped into (-pi, pi].
#include <string>
#include <vector>

#include "core/demonstration.hpp"
#include "core/rng.hpp"
#include "dmp_spline.hpp"

namespace valvesim::testing {

struct PoseTask {
  std::string name;
  std::vector<Vec3> points;     // key positions in a unit box (the last is the end)
  std::vector<Vec3> rotations;  // key rotation vectors of R R_end^T, rad (the last is 0)
  Vec3 end_rpy;                 // R_end
  double duration_s;
  bool crosses_pi;  // rpy yaw crosses +-pi, or the rotation passes 180 deg
};

/// Key rotations from key orientations given as rpy (each taken continuous with the next,
/// from the end backwards), relative to the last one.
inline std::vector<Vec3> RotationKeysFromRpy(const std::vector<Vec3>& rpy) {
  const Mat3 R_end = RotationFromRpy(rpy.back());
  std::vector<Vec3> keys(rpy.size(), Vec3::Zero());
  for (std::size_t k = rpy.size() - 1; k-- > 0;) {
    const Eigen::AngleAxisd aa(RotationFromRpy(rpy[k]) * R_end.transpose());
    Vec3 r = aa.angle() * aa.axis();
    const double n = r.norm();
    if (n > 1e-12) {  // the representative nearest the next key
      const Vec3 u = r / n;
      r = (n + 2.0 * kPi * std::round((u.dot(keys[k + 1]) - n) / (2.0 * kPi))) * u;
    }
    keys[k] = r;
  }
  return keys;
}

inline std::vector<PoseTask> PoseTasks() {
  const Vec3 screw_axis = Vec3(0.3, 0.2, 1.0).normalized();
  std::vector<Vec3> screw;
  for (double f : {1.0, 0.8, 0.6, 0.4, 0.2, 0.0})
    screw.push_back(-DegToRad(240.0) * f * screw_axis);
  return {
      {"pour",
       {{0.8, 0.2, -0.6}, {0.5, 0.5, -0.9}, {0.1, 0.4, -0.5}, {0.05, 0.1, -0.1}, {0, 0, 0}},
       {{-1.9, 0.1, 0.0}, {-1.5, 0.3, 0.1}, {-0.6, 0.2, 0.0}, {-0.1, 0.0, 0.0}, {0, 0, 0}},
       {0.3, 0.2, 0.8},
       8.0,
       false},
      {"yaw_through_pi",
       {{0.6, -0.4, -0.3}, {0.4, -0.1, -0.5}, {0.2, 0.1, -0.3}, {0, 0, 0}},
       RotationKeysFromRpy({{0.1, -0.2, DegToRad(145.0)},
                            {0.15, -0.1, DegToRad(170.0)},
                            {0.1, -0.05, DegToRad(195.0)},
                            {0.05, -0.1, DegToRad(205.0)}}),
       {0.05, -0.1, DegToRad(205.0)},
       6.0,
       true},
      {"near_gimbal_lock",
       {{0.4, 0.3, -0.5}, {0.2, 0.5, -0.6}, {0.0, 0.3, -0.4}, {0.0, 0.1, -0.1}, {0, 0, 0}},
       RotationKeysFromRpy({{0.4, 0.1, 0.6},
                            {0.3, 1.25, 0.2},
                            {0.15, DegToRad(88.5), -0.1},
                            {0.15, DegToRad(88.5), -0.2},
                            {0.2, 1.1, -0.3},
                            {0.2, 0.7, -0.4}}),
       {0.2, 0.7, -0.4},
       10.0,
       false},
      {"screw",
       {{0.1, 0.05, -0.6}, {0.06, 0.04, -0.4}, {0.02, 0.01, -0.2}, {0, 0, 0}},
       screw,
       {0.1, -0.3, 0.4},
       12.0,
       true},
      {"pick_place",
       {{0.9, 0.0, -0.3}, {0.7, 0.2, -0.8}, {0.3, 0.5, -0.8}, {0.05, 0.3, -0.3}, {0, 0, 0}},
       {{0.4, -0.3, 0.6}, {0.3, -0.2, 0.5}, {0.1, 0.1, 0.2}, {0.0, 0.05, 0.05}, {0, 0, 0}},
       {0.0, 0.0, 1.0},
       9.0,
       false},
      {"wipe",
       {{-0.5, 0.5, 0}, {0.5, 0.4, 0}, {-0.5, 0.2, 0}, {0.5, 0.1, 0}, {-0.2, 0.0, 0}, {0, 0, 0}},
       {{0.2, 0.1, 0}, {-0.2, 0.1, 0}, {0.2, 0.0, 0}, {-0.2, 0.0, 0}, {0.1, 0, 0}, {0, 0, 0}},
       {DegToRad(180.0) - 0.3, 0.1, -0.5},
       7.0,
       false},
  };
}

struct PoseTaskOptions {
  int count = 9;
  double size_m = 0.3;            // the unit box's side, m
  double duration_scale = 1.0;    // multiplies the task's duration
  double duration_spread = 0.15;  // durations uniform in (1 +- spread) x
  double rate_hz = 50.0;
  double point_jitter = 0.03;  // fraction of the size
  double rotation_jitter_rad = 0.03;
  double noise = 0.001;  // position noise, fraction of the size
  double noise_rad = 0.002;
  std::uint64_t seed = 11;
};

inline Vec3 Jitter(Rng* rng, double s) {
  return {rng->Normal(0.0, s), rng->Normal(0.0, s), rng->Normal(0.0, s)};
}

/// `o.count` demonstrations of `task`, seeded.
inline std::vector<Demonstration> PoseTaskDemos(const PoseTask& task,
                                                const PoseTaskOptions& o = {}) {
  Rng rng(o.seed, "pose_task/" + task.name);
  std::vector<Demonstration> demos;
  for (int m = 0; m < o.count; ++m) {
    std::vector<Vec3> pts = task.points, rots = task.rotations;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) pts[i] += Jitter(&rng, o.point_jitter);
    for (std::size_t i = 0; i + 1 < rots.size(); ++i)
      rots[i] += Jitter(&rng, o.rotation_jitter_rad);
    const Mat3 R_end =
        Eigen::AngleAxisd(0.2 * o.rotation_jitter_rad, Jitter(&rng, 1.0).normalized())
            .toRotationMatrix() *
        RotationFromRpy(task.end_rpy);
    const double D = o.duration_scale * task.duration_s *
                     rng.Uniform(1.0 - o.duration_spread, 1.0 + o.duration_spread);
    const double warp = rng.Uniform(-0.3, 0.3);
    const int samples = std::max(30, static_cast<int>(D * o.rate_hz));
    Demonstration d;
    d.source = task.name + " " + std::to_string(m);
    for (int k = 0; k < samples; ++k) {
      double u = static_cast<double>(k) / (samples - 1);
      if (k > 0 && k < samples - 1) u += rng.Uniform(-0.3, 0.3) / (samples - 1);
      const double w = TimeWarp(u, warp);
      const Vec3 r = ClampedBSpline(rots, w);
      const double angle = r.norm();
      const Mat3 R_rel =
          angle < 1e-12 ? Mat3::Identity() : Mat3(Eigen::AngleAxisd(angle, r / angle));
      const Mat3 R_noise =
          Eigen::AngleAxisd(o.noise_rad, Jitter(&rng, 1.0).normalized()).toRotationMatrix();
      d.t_s.push_back(u * D);
      d.p_VE_V_m.push_back(o.size_m * ClampedBSpline(pts, w) + Jitter(&rng, o.noise * o.size_m));
      d.rpy_VE_rad.push_back(RpyFromRotation(R_noise * R_rel * R_end));
    }
    demos.push_back(std::move(d));
  }
  return demos;
}

}  // namespace valvesim::testing
