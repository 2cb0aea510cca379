// LearnDmp (core/dmp_learn.cpp): the least squares written out independently, the ridge, the
// quaternion chart (Karcher goal, rotation vectors past pi), and the conditioning that no
// longer depends on the duration.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "core/dmp.hpp"
#include "core/dmp_report.hpp"
#include "dmp_synthetic_demos.hpp"
#include "dmp_task_demos.hpp"
#include "dmp_test_metrics.hpp"

namespace valvesim {
namespace {

using testing::SyntheticDemoOptions;
using testing::SyntheticDemos;

double MinJerk(double u) { return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u); }

// The weights of core/dmp.hpp's file comment, from the formula: Gaussians of standard
// deviation w T/(K-1) normalised, then blended onto the last one over the last spacing.
Eigen::RowVectorXd Weights(double tau, double T, int K, double w) {
  const double dc = T / (K - 1), sigma = w * dc;
  Eigen::RowVectorXd h(K);
  for (int i = 0; i < K; ++i) h[i] = std::exp(-std::pow(tau - i * dc, 2) / (2 * sigma * sigma));
  h /= h.sum();
  const double b = MinJerk(std::clamp((tau - (T - dc)) / dc, 0.0, 1.0));
  h *= 1.0 - b;
  h[K - 1] += b;
  return h;
}

// Demonstrations already on the learning grid (same duration, N uniform samples, no
// smoothing), so the learning targets y and the basis matrix can be built here independently.
struct GridProblem {
  Eigen::MatrixXd A, Y;  // one row per sample of every demonstration
  DmpParams p;
  std::vector<Demonstration> demos;
};

GridProblem MakeGridProblem() {
  GridProblem g;
  SyntheticDemoOptions o;
  o.samples = 120;
  o.duration_spread_s = 0.0;
  o.time_jitter = false;
  g.demos = SyntheticDemos(o);
  g.p.stiffness = "scalar";
  g.p.pin_goal = false;
  g.p.num_samples = o.samples;
  g.p.smoothing_points = 1;
  g.p.num_basis = 12;
  const int N = o.samples, K = g.p.num_basis, M = o.count;
  const double T = o.mean_duration_s, dt = T / (N - 1);
  g.A.resize(N * M, K);
  g.Y.resize(N * M, 6);
  for (int m = 0; m < M; ++m) {
    Demonstration d = g.demos[m];
    UnwrapDemonstration(&d);
    const double shift =
        UnwrapNear(d.rpy_VE_rad[0].z(), g.demos[0].rpy_VE_rad[0].z()) - d.rpy_VE_rad[0].z();
    auto x = [&](int k) {
      Vec6 v;
      v << d.p_VE_V_m[k], d.rpy_VE_rad[k] + Vec3(0, 0, shift);
      return v;
    };
    std::vector<Vec6> xd(N), xdd(N);
    for (int k = 0; k < N; ++k) {
      xd[k] = k == 0       ? (x(1) - x(0)) / dt
              : k == N - 1 ? (x(k) - x(k - 1)) / dt
                           : (x(k + 1) - x(k - 1)) / (2 * dt);
    }
    for (int k = 0; k < N; ++k) {
      xdd[k] = k == 0       ? (xd[1] - xd[0]) / dt
               : k == N - 1 ? (xd[k] - xd[k - 1]) / dt
                            : (xd[k + 1] - xd[k - 1]) / (2 * dt);
    }
    for (int k = 0; k < N; ++k) {
      g.A.row(m * N + k) = Weights(k * dt, T, K, g.p.basis_width);
      g.Y.row(m * N + k) = (x(k) + xd[k] * g.p.kv / g.p.kp + xdd[k] / g.p.kp).transpose();
    }
  }
  return g;
}

TEST(DmpLearn, ScalarStiffnessAttractorsMatchDirectLeastSquares) {
  GridProblem g = MakeGridProblem();
  g.p.ridge = 0.0;
  const DmpModel model = LearnDmp(g.demos, g.p);
  const Eigen::MatrixXd MU = g.A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(g.Y);
  for (int i = 0; i < g.p.num_basis; ++i) {
    EXPECT_LT((model.attractors[i] - MU.row(i).transpose()).norm(), 1e-6) << i;
    EXPECT_EQ(model.stiffness[i], g.p.kp * Mat6::Identity());
  }
  // Pinning the goal fixes the last attractor at the mean end pose, exactly.
  g.p.pin_goal = true;
  const DmpModel pinned = LearnDmp(g.demos, g.p);
  EXPECT_EQ(pinned.attractors.back(), pinned.goal);
}

// The ridge adds lambda |mu_i - y(c_i)|^2 with lambda = ridge * mean(diag(A^T A)) (per
// demonstration: the learner solves on the mean), y(c_i) the mean target at the sample
// nearest the centre.
TEST(DmpLearn, RidgePullsEachAttractorTowardTheTargetAtItsCentre) {
  GridProblem g = MakeGridProblem();
  g.p.ridge = 0.05;  // large, so that its effect is far above the solver's rounding
  const DmpModel model = LearnDmp(g.demos, g.p);
  const int N = g.p.num_samples, K = g.p.num_basis, M = static_cast<int>(g.demos.size());
  const Eigen::MatrixXd H = g.A.topRows(N);  // the same basis for every demonstration
  Eigen::MatrixXd Ybar = Eigen::MatrixXd::Zero(N, 6);
  for (int m = 0; m < M; ++m) Ybar += g.Y.middleRows(m * N, N) / M;
  Eigen::MatrixXd AtA = H.transpose() * H, Atb = H.transpose() * Ybar;
  const double lambda = g.p.ridge * AtA.trace() / K;
  for (int i = 0; i < K; ++i) {
    const int k = static_cast<int>(std::lround(static_cast<double>(i) * (N - 1) / (K - 1)));
    AtA(i, i) += lambda;
    Atb.row(i) += lambda * Ybar.row(k);
  }
  const Eigen::MatrixXd MU = AtA.ldlt().solve(Atb);
  double moved = 0.0;
  for (int i = 0; i < K; ++i) {
    EXPECT_LT((model.attractors[i] - MU.row(i).transpose()).norm(), 1e-9) << i;
    moved = std::max(
        moved, (MU.row(i) -
                Ybar.row(static_cast<int>(std::lround(static_cast<double>(i) * (N - 1) / (K - 1)))))
                   .norm());
  }
  EXPECT_GT(moved, 0.0);
  // The default ridge changes a well-conditioned fit by far less than the data's noise.
  g.p.ridge = 0.0;
  const DmpModel plain = LearnDmp(g.demos, g.p);
  g.p.ridge = DmpParams{}.ridge;
  const DmpModel ridged = LearnDmp(g.demos, g.p);
  for (int i = 0; i < K; ++i) {
    EXPECT_LT((plain.attractors[i] - ridged.attractors[i]).norm(), 1e-5) << i;
  }
}

// The width follows the spacing, so the basis is as well conditioned for a 1 s movement as
// for a 200 s one; the old variance (0.8 T / K in s^2) gave 1e12 at 3 s and 7 at 49 s.
TEST(DmpLearn, ConditioningDoesNotDependOnTheDuration) {
  double first = 0.0;
  for (double T : {1.0, 3.0, 49.0, 200.0}) {
    SyntheticDemoOptions o;
    o.mean_duration_s = T;
    o.duration_spread_s = 0.1 * T;
    const DmpModel model = LearnDmp(SyntheticDemos(o), DmpParams{});
    const double cond = ReportOnDmp(model, T / 100).condition_number;
    if (first == 0.0) first = cond;
    EXPECT_NEAR(cond, first, 1e-6 * first) << T;
    // Independently: the singular values of the basis matrix on the grid.
    const int N = model.params.num_samples, K = model.num_basis();
    Eigen::MatrixXd H(N, K - 1);
    for (int k = 0; k < N; ++k) {
      H.row(k) = Weights(k * model.duration_s / (N - 1), model.duration_s, K, 0.7).head(K - 1);
    }
    const Eigen::VectorXd sv = H.jacobiSvd().singularValues();
    EXPECT_NEAR(cond, sv(0) / sv(K - 2), 1e-6 * cond) << T;
  }
  EXPECT_LT(first, 10.0);
  DmpParams wide;
  wide.basis_width = 2.7;
  EXPECT_GT(ReportOnDmp(LearnDmp(SyntheticDemos(), wide), 0.05).condition_number, 1e10);
}

// Quaternion mode with the default learned stiffness and refit, on a 240 deg screw: the
// attractors are rotation vectors relative to the goal, some beyond pi, and the
// reproduction follows the demonstrations (the issue saw 22-149 deg errors here).
TEST(DmpLearn, QuaternionModeWithLearnedStiffnessFollowsARotationPastPi) {
  const auto task = testing::PoseTasks()[3];
  ASSERT_EQ(task.name, "screw");
  const auto demos = testing::PoseTaskDemos(task);
  DmpParams p;
  p.orientation = "quaternion";
  const DmpModel model = LearnDmp(demos, p);
  double largest = 0.0;
  for (const Vec6& mu : model.attractors) largest = std::max(largest, mu.tail<3>().norm());
  EXPECT_GT(largest, kPi);
  EXPECT_EQ(model.attractors.back().tail<3>(), Vec3::Zero());  // the goal, exactly
  const auto r = testing::MeasureAgainstDemos(model, demos, 0.05, 2.0 * model.duration_s);
  EXPECT_LT(r.rms_deg, 1.0);
  EXPECT_LT(r.end_deg, 0.5);
  EXPECT_LT(r.post_deg, 0.5);
}

// The quaternion goal is the mean of the end orientations as rotations (near gimbal lock
// the mean of the Euler angles is not).
TEST(DmpLearn, QuaternionGoalIsTheMeanEndRotation) {
  const auto demos = testing::PoseTaskDemos(testing::PoseTasks()[2]);
  DmpParams p;
  p.orientation = "quaternion";
  const DmpModel model = LearnDmp(demos, p);
  EXPECT_LT(
      testing::AngleDeg(testing::PoseRotation(model.goal), testing::RawMeanRotation(demos, 1.0)),
      1e-3);
  EXPECT_LT(
      testing::AngleDeg(testing::PoseRotation(model.start), testing::RawMeanRotation(demos, 0.0)),
      0.1);
}

TEST(DmpLearn, RejectsUnidentifiableAttractorsWithoutARidge) {
  SyntheticDemoOptions o;
  o.samples = 40;
  DmpParams p;
  p.num_basis = 40;
  p.num_samples = 40;
  p.basis_width = 6.0;
  p.ridge = 0.0;
  try {
    LearnDmp(SyntheticDemos(o), p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dmp.ridge"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace valvesim
