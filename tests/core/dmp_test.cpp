#include "core/dmp.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <atomic>
#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"  // the hot paths allocate nothing
#include "core/scenario.hpp"
#include "dmp_synthetic_demos.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::SyntheticDemoOptions;
using testing::SyntheticDemos;

// The mean demonstration position at phase time tau (demos time-normalised to duration T),
// computed here from the raw samples, independently of the model's preprocessing.
Vec3 RawMeanPosition(const std::vector<Demonstration>& demos, double tau, double T) {
  const double u = std::clamp(tau / T, 0.0, 1.0);
  Vec3 sum = Vec3::Zero();
  for (const auto& d : demos) {
    const double t = d.t_s.front() + u * d.duration_s();
    std::size_t j = 0;
    while (j + 2 < d.t_s.size() && d.t_s[j + 1] < t) ++j;
    const double f = std::clamp((t - d.t_s[j]) / (d.t_s[j + 1] - d.t_s[j]), 0.0, 1.0);
    sum += (1.0 - f) * d.p_VE_V_m[j] + f * d.p_VE_V_m[j + 1];
  }
  return sum / static_cast<double>(demos.size());
}

double AngleBetweenDeg(const Vec6& a, const Vec6& b) {
  return RadToDeg(RotationAngle(RotationFromRpy(Vec3(a.tail<3>())) *
                                RotationFromRpy(Vec3(b.tail<3>())).transpose()));
}

struct Reproduction {
  double rms_m = 0.0;
  double max_m = 0.0;
  Vec6 final_pose = Vec6::Zero();
};

// Rolls out from the mean start over T plus `settle_s`, measuring the distance to the raw
// demonstration mean over [0, T].
Reproduction Reproduce(const DmpModel& model, const std::vector<Demonstration>& demos,
                       double settle_s = 15.0) {
  const DmpRollout r = Rollout(model, model.start, 0.05, model.duration_s + settle_s);
  Reproduction out;
  int n = 0;
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    if (r.tau_s[k] > model.duration_s) break;
    const double e =
        (r.x[k].head<3>() - RawMeanPosition(demos, r.tau_s[k], model.duration_s)).norm();
    out.rms_m += e * e;
    out.max_m = std::max(out.max_m, e);
    ++n;
  }
  out.rms_m = std::sqrt(out.rms_m / n);
  out.final_pose = r.x.back();
  return out;
}

Vec6 MeanEndPose(const std::vector<Demonstration>& demos) {
  Vec6 sum = Vec6::Zero();
  for (auto d : demos) {
    UnwrapDemonstration(&d);
    sum.head<3>() += d.p_VE_V_m.back();
    // Align each demo with the first by whole turns, as learning does.
    for (int a = 0; a < 3; ++a) {
      const double shift =
          UnwrapNear(d.rpy_VE_rad[0][a], demos[0].rpy_VE_rad[0][a]) - d.rpy_VE_rad[0][a];
      sum[3 + a] += d.rpy_VE_rad.back()[a] + shift;
    }
  }
  return sum / static_cast<double>(demos.size());
}

TEST(Dmp, LearnedStiffnessRolloutFollowsTheDemoMeanAndReachesTheGoal) {
  const auto demos = SyntheticDemos();
  const DmpModel model = LearnDmp(demos, DmpParams{});
  const Reproduction rep = Reproduce(model, demos);
  EXPECT_LT(rep.rms_m, 0.002);
  EXPECT_LT(rep.max_m, 0.005);
  const Vec6 goal = MeanEndPose(demos);
  EXPECT_LT((rep.final_pose.head<3>() - goal.head<3>()).norm(), 0.001);
  EXPECT_LT(AngleBetweenDeg(rep.final_pose, goal), 0.5);
  // The model's own metric agrees with the independent mean.
  const DmpRollout r = Rollout(model, model.start, 0.05, model.duration_s);
  EXPECT_NEAR(RmsToDemoMean(model, r), rep.rms_m, 0.0005);
}

// Without the refit (the authors' code) the learned stiffness, lower than kp where the
// demonstrations move, makes the reproduction lag by centimetres; without the pinned goal
// the last, free attractor (where the reproduction settles) lies off the goal, if only by
// less than 0.1 mm thanks to the end blend. Both options earn their place.
TEST(Dmp, RefitAndPinnedGoalAreWhatKeepTheLearnedStiffnessOnTrack) {
  const auto demos = SyntheticDemos();
  DmpParams p;
  p.refit_attractors = false;
  EXPECT_GT(Reproduce(LearnDmp(demos, p), demos).rms_m, 0.01);
  const Vec3 goal = MeanEndPose(demos).head<3>();
  const Reproduction pinned = Reproduce(LearnDmp(demos, DmpParams{}), demos);
  EXPECT_LT((pinned.final_pose.head<3>() - goal).norm(), 1e-9);
  p = DmpParams{};
  p.pin_goal = false;
  const Reproduction unpinned = Reproduce(LearnDmp(demos, p), demos);
  EXPECT_GT((unpinned.final_pose.head<3>() - goal).norm(), 1e-5);
  EXPECT_LT((unpinned.final_pose.head<3>() - goal).norm(), 1e-4);
}

TEST(Dmp, YawCrossingPiIsLearnedContinuously) {
  const auto demos = SyntheticDemos();
  const DmpModel model = LearnDmp(demos, DmpParams{});
  // Yaw goes 2.8 -> 3.6 rad through pi; wrapped input and a demo a turn off must not matter.
  EXPECT_NEAR(model.start[5], 2.8, 0.01);
  EXPECT_NEAR(model.goal[5], 3.6, 0.01);
  for (std::size_t i = 1; i < model.attractors.size(); ++i) {
    EXPECT_LT(std::abs(model.attractors[i][5] - model.attractors[i - 1][5]), 0.3) << i;
  }
  const DmpRollout r = Rollout(model, model.start, 0.05, model.duration_s);
  for (std::size_t k = 1; k < r.x.size(); ++k) {
    EXPECT_LT(std::abs(r.x[k][5] - r.x[k - 1][5]), 0.05) << k;
  }
  // Starting from a yaw reported a turn off (-3.48 = 2.8 - 2 pi) changes nothing.
  Vec6 x0 = model.start;
  x0[5] -= 2.0 * kPi;
  const DmpRollout shifted = Rollout(model, x0, 0.05, model.duration_s);
  EXPECT_EQ(shifted.x.back(), r.x.back());
}

TEST(Dmp, LearnedStiffnessEigenvaluesSpanKpMinToKpMax) {
  DmpParams params;
  params.kp_min = 8.0;
  params.kp_max = 50.0;
  const DmpModel model = LearnDmp(SyntheticDemos(), params);
  double lo = 1e300, hi = -1e300;
  for (const Mat6& K : model.stiffness) {
    EXPECT_LE((K - K.transpose()).norm(), 0.0);
    const Vec6 ev = Eigen::SelfAdjointEigenSolver<Mat6>(K).eigenvalues();
    lo = std::min(lo, ev.minCoeff());
    hi = std::max(hi, ev.maxCoeff());
  }
  EXPECT_GE(lo, 8.0 - 1e-9);
  EXPECT_LE(hi, 50.0 + 1e-9);
  EXPECT_NEAR(lo, 8.0, 1e-6);  // the rescaling uses the whole range
  EXPECT_NEAR(hi, 50.0, 1e-6);
}

TEST(Dmp, PerturbedReproductionReconvergesToTheGoal) {
  const auto demos = SyntheticDemos();
  const DmpModel model = LearnDmp(demos, DmpParams{});
  DmpReproducer rep(model);
  rep.Reset(model.start);
  const double dt = 0.05;
  while (rep.state().tau_s < 0.5 * model.duration_s) rep.Step(dt, nullptr);
  Vec6 offset;
  offset << 0.08, -0.05, 0.06, 0.0, 0.0, 0.0;
  rep.SetState(rep.state().x + offset, rep.state().xd);
  const double t_push = rep.state().tau_s;
  EXPECT_GT((rep.state().x.head<3>() - RawMeanPosition(demos, t_push, model.duration_s)).norm(),
            0.09);
  while (rep.state().t_s < model.duration_s + 15.0) rep.Step(dt, nullptr);
  EXPECT_TRUE(rep.state().finished);
  const Vec6 goal = MeanEndPose(demos);
  EXPECT_LT((rep.state().x.head<3>() - goal.head<3>()).norm(), 0.001);
  EXPECT_LT(AngleBetweenDeg(rep.state().x, goal), 0.5);
}

TEST(Dmp, PhaseStoppingSlowsThePhaseWhileTheTrackingErrorIsLarge) {
  DmpParams p;
  p.phase = "stopping";
  p.phase_stop_gain_per_m2 = 400.0;
  const DmpModel model = LearnDmp(SyntheticDemos(), p);
  DmpReproducer rep(model);
  rep.Reset(model.start);
  const double dt = 0.05;
  // 10 cm behind: rate 1 / (1 + 400 * 0.01) = 1/5, so 5 s of clock time advance the phase 1 s.
  for (int k = 0; k < 100; ++k) {
    Vec6 actual = rep.state().x;
    actual[0] += 0.1;
    rep.Step(dt, &actual);
  }
  EXPECT_NEAR(rep.state().t_s, 5.0, 1e-9);
  EXPECT_NEAR(rep.state().tau_s, 1.0, 1e-9);
  EXPECT_NEAR(rep.state().tracking_error_m, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(rep.state().s, std::exp(-p.alpha * rep.state().tau_s));
  // Orientation error counts through the rotation weight: 0.5 rad * 0.1 m/rad = 5 cm.
  {
    Vec6 actual = rep.state().x;
    actual[5] += 0.5;
    rep.Step(dt, &actual);
    EXPECT_NEAR(rep.state().tracking_error_m, 0.05, 1e-9);
    EXPECT_NEAR(rep.state().tau_s, 1.0 + dt / (1.0 + 400.0 * 0.0025), 1e-9);
  }
  // Tracking well: the phase runs with the clock again.
  const double tau_before = rep.state().tau_s;
  for (int k = 0; k < 20; ++k) {
    const Vec6 actual = rep.state().x;
    rep.Step(dt, &actual);
  }
  EXPECT_NEAR(rep.state().tau_s - tau_before, 1.0, 1e-9);
  // Without a measurement, or with phase "time", the error is ignored.
  p.phase = "time";
  DmpReproducer plain(LearnDmp(SyntheticDemos(), p));
  Vec6 far = plain.state().x;
  far[0] += 1.0;
  for (int k = 0; k < 20; ++k) plain.Step(dt, &far);
  EXPECT_NEAR(plain.state().tau_s, 1.0, 1e-9);
}

TEST(Dmp, QuaternionOrientationReproducesTheDemoMean) {
  const auto demos = SyntheticDemos();
  DmpParams p;
  p.orientation = "quaternion";
  const DmpModel model = LearnDmp(demos, p);
  const Reproduction rep = Reproduce(model, demos);
  EXPECT_LT(rep.rms_m, 0.003);
  const Vec6 goal = MeanEndPose(demos);
  EXPECT_LT((rep.final_pose.head<3>() - goal.head<3>()).norm(), 0.001);
  EXPECT_LT(AngleBetweenDeg(rep.final_pose, goal), 0.5);
  // Orientation along the way stays near the rpy model's.
  const DmpModel rpy_model = LearnDmp(demos, DmpParams{});
  const DmpRollout a = Rollout(model, model.start, 0.1, model.duration_s);
  const DmpRollout b = Rollout(rpy_model, rpy_model.start, 0.1, model.duration_s);
  for (std::size_t k = 0; k < a.x.size(); ++k) EXPECT_LT(AngleBetweenDeg(a.x[k], b.x[k]), 2.0) << k;
}

TEST(Dmp, LearningAndReproductionAreDeterministic) {
  const DmpModel a = LearnDmp(SyntheticDemos(), DmpParams{});
  const DmpModel b = LearnDmp(SyntheticDemos(), DmpParams{});
  ASSERT_EQ(a.attractors.size(), b.attractors.size());
  for (std::size_t i = 0; i < a.attractors.size(); ++i) {
    EXPECT_EQ(a.attractors[i], b.attractors[i]);
    EXPECT_EQ(a.stiffness[i], b.stiffness[i]);
  }
  const DmpRollout ra = Rollout(a, a.start, 0.05, 30.0);
  const DmpRollout rb = Rollout(b, b.start, 0.05, 30.0);
  EXPECT_EQ(ra.x, rb.x);
}

TEST(Dmp, StepDoesNotAllocate) {
  g_count_allocations = true;
  { std::vector<double> probe(3); }
  g_count_allocations = false;
  ASSERT_GT(g_allocations.load(), 0) << "the allocation counter does not count";
  for (const char* orientation : {"rpy", "quaternion"}) {
    DmpParams p;
    p.orientation = orientation;
    p.phase = "stopping";
    DmpReproducer rep(LearnDmp(SyntheticDemos(), p));
    const Vec6 actual = rep.state().x;
    g_allocations = 0;
    g_count_allocations = true;
    rep.Reset(actual);
    for (int k = 0; k < 500; ++k) rep.Step(0.05, &actual);
    rep.SetState(actual, Vec6::Zero());
    g_count_allocations = false;
    EXPECT_EQ(g_allocations.load(), 0) << orientation;
  }
}

TEST(Dmp, WeightsAreNormalisedAndFiniteFarFromTheCentres) {
  const DmpModel model = LearnDmp(SyntheticDemos(), DmpParams{});
  std::vector<double> h(model.centers_s.size());
  for (double tau : {-5.0, 0.0, 3.3, 10.0, model.duration_s, 1e4}) {
    DmpBasisWeights(model, tau, h.data());
    double sum = 0.0;
    for (double w : h) {
      EXPECT_TRUE(std::isfinite(w));
      sum += w;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << tau;
  }
  DmpBasisWeights(model, 1e4, h.data());
  EXPECT_EQ(h.back(), 1.0);
  // The width is relative to the spacing, so it does not grow with T.
  const double sigma = 0.7 * model.duration_s / 29;
  EXPECT_NEAR(model.variance_s2, sigma * sigma, 1e-12);
}

// A re-approach after a failed grasp plays the learned movement's end: from the last phase at
// which the demonstrations' mean was as far from the goal as E is, the reproduction goes on
// toward the goal, never back out to where the demonstrations started.
TEST(Dmp, AReapproachFromAPhaseGoesOnToTheGoal) {
  const DmpModel model = LearnDmp(SyntheticDemos(), DmpParams{});
  const Vec3 goal = model.goal.head<3>();
  const double start_m = (model.start.head<3>() - goal).norm();
  ASSERT_GT(start_m, 0.1);
  const double d_m = 0.3 * start_m;
  const double tau0 = PhaseAtDistance(model, d_m);
  EXPECT_GT(tau0, 0.0);
  EXPECT_LT(tau0, model.duration_s);
  EXPECT_GE((MeanPoseAt(model, tau0).head<3>() - goal).norm(), d_m - 1e-12);
  const std::size_t N = model.mean_pose.size();
  for (std::size_t k = 0; k < N; ++k) {  // and the mean never gets that far again
    if (model.duration_s * static_cast<double>(k) / (N - 1) > tau0 + 1e-9) {
      EXPECT_LT((model.mean_pose[k].head<3>() - goal).norm(), d_m) << k;
    }
  }
  EXPECT_EQ(PhaseAtDistance(model, 0.0), model.duration_s);
  EXPECT_EQ(PhaseAtDistance(model, 10.0), 0.0);

  DmpReproducer rep(model);
  Vec6 x0 = MeanPoseAt(model, tau0);
  rep.Reset(x0, Vec6::Zero(), tau0);
  EXPECT_DOUBLE_EQ(rep.state().tau_s, tau0);
  EXPECT_DOUBLE_EQ(rep.state().s, std::exp(-model.params.alpha * tau0));
  double farthest_m = 0.0;
  const double dt = 0.01;
  for (double t = 0.0; t < model.duration_s - tau0; t += dt) {
    farthest_m = std::max(farthest_m, (rep.Step(dt, nullptr).x.head<3>() - goal).norm());
  }
  for (int i = 0; i < 1000; ++i) rep.Step(dt, nullptr);
  EXPECT_TRUE(rep.state().finished);
  EXPECT_LT((rep.state().x.head<3>() - goal).norm(), 0.002);
  EXPECT_LT(farthest_m, 1.2 * d_m) << "it went back toward the demonstrations' start";
  // From phase 0 (the whole movement) the same start first heads out toward the start.
  rep.Reset(x0);
  farthest_m = 0.0;
  for (double t = 0.0; t < model.duration_s; t += dt) {
    farthest_m = std::max(farthest_m, (rep.Step(dt, nullptr).x.head<3>() - goal).norm());
  }
  EXPECT_GT(farthest_m, 2.0 * d_m);
}

TEST(Dmp, RmsToDemoMeanAlignsByPhase) {
  const DmpModel model = LearnDmp(SyntheticDemos(), DmpParams{});
  std::vector<double> tau;
  std::vector<Vec3> p;
  const std::size_t N = model.mean_pose.size();
  for (std::size_t k = 0; k < N; ++k) {
    tau.push_back(model.duration_s * static_cast<double>(k) / (N - 1));
    p.emplace_back(model.mean_pose[k].head<3>() + Vec3(0.0, 0.01, 0.0));
  }
  tau.push_back(model.duration_s + 100.0);  // past the end: compared with the end position
  p.emplace_back(model.mean_pose.back().head<3>() + Vec3(0.01, 0.0, 0.0));
  EXPECT_NEAR(RmsToDemoMean(model, tau, p), 0.01, 1e-12);
  EXPECT_THROW(RmsToDemoMean(model, {}, {}), std::invalid_argument);
}

TEST(Dmp, MalformedDemonstrationsAreRejectedByIndexAndSource) {
  auto demos = SyntheticDemos();
  demos[2].t_s[10] = demos[2].t_s[9];
  try {
    LearnDmp(demos, DmpParams{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("demonstration 2 (synthetic 2): time must increase strictly: "
                                    "sample 10"));
  }
  EXPECT_THROW(LearnDmp({}, DmpParams{}), std::invalid_argument);
  DmpModel broken = LearnDmp(SyntheticDemos(), DmpParams{});
  broken.stiffness[3](0, 0) = -1.0;
  EXPECT_THAT(DmpModelProblem(broken), HasSubstr("stiffness 3"));
  EXPECT_THROW(DmpReproducer{broken}, std::invalid_argument);
}

}  // namespace
}  // namespace valvesim
