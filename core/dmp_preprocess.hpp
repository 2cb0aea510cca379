#pragma once
// Step 1-2 of learning (core/dmp.hpp): the demonstrations resampled onto the common grid
// tau_k = k T/(N-1), k < N, in learning coordinates, differentiated, and reduced to what the
// least squares and the stiffness need: per-sample means over the demonstrations and the
// across-demonstration covariance of the learning target. Demonstrations stream through a few
// reused buffers (nothing per demonstration is kept), so learning touches little memory.
// Internal to core/dmp_learn.cpp and its tests.
#include <vector>

#include "core/dmp.hpp"

namespace valvesim::dmp_internal {

using Traj = std::vector<Vec6>;

/// One sample of the grid: means over the demonstrations, learning coordinates.
struct GridSample {
  Vec6 x, xd, xdd;  // pose, velocity and acceleration
  Vec6 y;           // target x + xd kv/kp + xdd/kp
  Mat6 y_cov;       // across-demonstration covariance of the target
};

struct LearningData {
  int num_demos = 0;
  int N = 0;                        // samples per demonstration on the grid
  double T = 0.0;                   // mean duration, s
  double dt = 0.0;                  // grid step T/(N-1), s
  std::vector<GridSample> samples;  // N, in one block: learning touches little memory
  Traj mean_pose;                   // p and rpy, mean over the demonstrations (unsmoothed)
  Vec6 goal_coords = Vec6::Zero();  // the mean end pose in learning coordinates
  Vec3 goal_rpy = Vec3::Zero();     // the goal orientation (quaternion mode: R_goal's rpy)
};

/// Preprocesses `demos` (valid, non-empty) with the parameters `p` and the resolved damping
/// kv, 1/s.
LearningData PreprocessDemonstrations(const std::vector<Demonstration>& demos, const DmpParams& p,
                                      double kv);

/// The Karcher mean of the rotations: R with sum_m log(R_m R^T) = 0.
Mat3 MeanRotation(const std::vector<Mat3>& Rs);

}  // namespace valvesim::dmp_internal
