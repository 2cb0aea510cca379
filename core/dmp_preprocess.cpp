#include "core/dmp_preprocess.hpp"

#include <algorithm>
#include <cmath>

#include "core/dmp_internal.hpp"

namespace valvesim::dmp_internal {
namespace {

// N poses (p, rpy) at equal steps over the demonstration's own duration, linear interpolation.
// The angles are unwrapped along the way, the first one moved by whole turns to within pi of
// `start_reference` (the first demonstration's start), so demonstrations average angle by
// angle. Only the poses from `first` on are written (the angles are unwrapped all the same).
void ResampleInto(const Demonstration& d, int N, const Vec3& start_reference, Traj* out,
                  int first = 0) {
  const double t0 = d.t_s.front();
  const double D = d.duration_s();
  std::size_t j = 0;
  Vec3 a = UnwrapRpyNear(d.rpy_VE_rad[0], start_reference);
  Vec3 b = UnwrapRpyNear(d.rpy_VE_rad[1], a);
  for (int k = first; k < N; ++k) {
    const double t = k == N - 1 ? d.t_s.back() : t0 + D * k / (N - 1);
    while (j + 2 < d.t_s.size() && d.t_s[j + 1] < t) {
      ++j;
      a = b;
      b = UnwrapRpyNear(d.rpy_VE_rad[j + 1], a);
    }
    const double f = std::clamp((t - d.t_s[j]) / (d.t_s[j + 1] - d.t_s[j]), 0.0, 1.0);
    Vec6& x = (*out)[static_cast<std::size_t>(k)];
    x.head<3>() = (1.0 - f) * d.p_VE_V_m[j] + f * d.p_VE_V_m[j + 1];
    x.tail<3>() = (1.0 - f) * a + f * b;
  }
}

// Centred moving average of `width` (odd) samples; the window shrinks at the ends.
void SmoothInto(const Traj& in, int width, Traj* out) {
  const int N = static_cast<int>(in.size());
  for (int k = 0; k < N; ++k) {
    const int r = std::min({width / 2, k, N - 1 - k});
    Vec6 sum = Vec6::Zero();
    for (int j = k - r; j <= k + r; ++j) sum += in[static_cast<std::size_t>(j)];
    (*out)[static_cast<std::size_t>(k)] = sum / (2 * r + 1);
  }
}

// Central differences inside, one-sided at the two ends; in place.
void Differentiate(double dt, Traj* v) {
  const std::size_t N = v->size();
  Traj& x = *v;
  Vec6 previous = x[0];
  x[0] = (x[1] - x[0]) / dt;
  for (std::size_t k = 1; k + 1 < N; ++k) {
    const Vec6 current = x[k];
    x[k] = (x[k + 1] - previous) / (2.0 * dt);
    previous = current;
  }
  x[N - 1] = (x[N - 1] - previous) / dt;
}

// The unit quaternion of RotationFromRpy(rpy): Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Quaterniond QuaternionFromRpy(const Vec3& rpy) {
  return Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
         Eigen::AngleAxisd(rpy.x(), Vec3::UnitX());
}

// Quaternion mode: the orientation of every pose becomes the rotation vector of
// R_VE R_goal^T, continuous along the demonstration from its end (the principal value). In
// quaternions, without the rotation matrices: a third less work, the same to round-off.
void ToRotationVectors(const Vec3& goal_rpy, Traj* poses) {
  const Eigen::Quaterniond q_goal_inverse = QuaternionFromRpy(goal_rpy).conjugate();
  Vec3 reference = Vec3::Zero();
  for (auto it = poses->rbegin(); it != poses->rend(); ++it) {
    const Eigen::Quaterniond q_rel = QuaternionFromRpy(Vec3(it->tail<3>())) * q_goal_inverse;
    reference = UnwrapRotationVector(LogRotation(q_rel), reference);
    it->tail<3>() = reference;
  }
}

// Quaternion mode: the mean pose in rpy from the mean in learning coordinates, in place,
// unwrapped from the goal backwards.
void MeanPoseFromRotationVectors(const Mat3& R_goal, const Vec3& goal_rpy, Traj* mean) {
  Vec3 reference = goal_rpy;
  for (auto it = mean->rbegin(); it != mean->rend(); ++it) {
    const Mat3 R = ExpRotation(Vec3(it->tail<3>())).toRotationMatrix() * R_goal;
    reference = UnwrapRpyNear(RpyFromRotation(R), reference);
    it->tail<3>() = reference;
  }
}

// Quaternion mode: R_goal, the Karcher mean of the end orientations, through its rpy (so a
// saved model reproduces it bit for bit), taken near the mean of the aligned end angles.
Vec3 QuaternionGoalRpy(const std::vector<Demonstration>& demos, int N, const Vec3& reference,
                       Traj* scratch) {
  std::vector<Mat3> ends;
  Vec3 mean_end = Vec3::Zero();
  for (const auto& d : demos) {
    ResampleInto(d, N, reference, scratch, N - 1);  // the end alone
    mean_end += scratch->back().tail<3>() / static_cast<double>(demos.size());
    ends.push_back(RotationFromRpy(Vec3(scratch->back().tail<3>())));
  }
  return UnwrapRpyNear(RpyFromRotation(MeanRotation(ends)), mean_end);
}

// Adds one demonstration (pose, velocity, acceleration on the grid) to the per-sample means
// and to Welford's co-moment of the target (in y_cov, made the covariance once all are in).
void Accumulate(const Traj& x, const Traj& xd, const Traj& xdd, int count, double kp, double kv,
                LearningData* d) {
  const double inv_m = 1.0 / d->num_demos;
  for (std::size_t k = 0; k < d->samples.size(); ++k) {
    GridSample& s = d->samples[k];
    s.x += x[k] * inv_m;
    s.xd += xd[k] * inv_m;
    s.xdd += xdd[k] * inv_m;
    const Vec6 y = x[k] + xd[k] * (kv / kp) + xdd[k] / kp;
    const Vec6 delta = y - s.y;
    s.y += delta / count;
    s.y_cov.noalias() += delta * (y - s.y).transpose();
  }
}

}  // namespace

Mat3 MeanRotation(const std::vector<Mat3>& Rs) {
  Mat3 R = Rs.front();
  for (int iter = 0; iter < 20; ++iter) {
    Vec3 mean = Vec3::Zero();
    for (const Mat3& Rm : Rs) mean += LogRotation(Mat3(Rm * R.transpose()));
    mean /= static_cast<double>(Rs.size());
    R = ExpRotation(mean).toRotationMatrix() * R;
    if (mean.norm() < 1e-15) break;
  }
  return R;
}

LearningData PreprocessDemonstrations(const std::vector<Demonstration>& demos, const DmpParams& p,
                                      double kv) {
  LearningData d;
  d.num_demos = static_cast<int>(demos.size());
  d.N = p.num_samples;
  for (const auto& demo : demos) d.T += demo.duration_s() / d.num_demos;
  d.dt = d.T / (d.N - 1);
  const auto N = static_cast<std::size_t>(d.N);
  d.samples.assign(N, {Vec6::Zero(), Vec6::Zero(), Vec6::Zero(), Vec6::Zero(), Mat6::Zero()});
  const Vec3 reference = demos.front().rpy_VE_rad.front();
  const bool quaternion = p.orientation == "quaternion";
  Mat3 R_goal = Mat3::Identity();
  {
    Traj pose(N), vel(N), acc(N);
    if (quaternion) {
      d.goal_rpy = QuaternionGoalRpy(demos, d.N, reference, &pose);
      R_goal = RotationFromRpy(d.goal_rpy);
    }
    int count = 0;
    for (const auto& demo : demos) {
      ResampleInto(demo, d.N, reference, &pose);
      if (quaternion) ToRotationVectors(d.goal_rpy, &pose);
      SmoothInto(pose, p.smoothing_points, &vel);
      Differentiate(d.dt, &vel);
      SmoothInto(vel, p.smoothing_points, &acc);
      Differentiate(d.dt, &acc);
      Accumulate(pose, vel, acc, ++count, p.kp, kv, &d);
    }
  }
  for (GridSample& s : d.samples) {
    const Mat6 m2 = s.y_cov;
    s.y_cov = (0.5 / d.num_demos) * (m2 + m2.transpose());
  }
  // The unsmoothed mean, in p and rpy (quaternion mode: from the rotation vectors).
  d.mean_pose.resize(N);
  for (std::size_t k = 0; k < N; ++k) d.mean_pose[k] = d.samples[k].x;
  if (quaternion) {
    MeanPoseFromRotationVectors(R_goal, d.goal_rpy, &d.mean_pose);
    d.goal_coords << d.samples.back().x.head<3>(), Vec3::Zero();  // the chart's origin
  } else {
    d.goal_rpy = d.samples.back().x.tail<3>();
    d.goal_coords = d.samples.back().x;
  }
  return d;
}

}  // namespace valvesim::dmp_internal
