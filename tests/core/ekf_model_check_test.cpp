// Model aiding's consistency check (NavigationParams::model_check_window, EkfSlam::CheckModel):
// a filter whose model is right keeps trusting it, through an unknown load and a push; a
// thruster that gives half of what it is told ends the trust, after which the filter is the
// constant-velocity one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/ekf_slam.hpp"
#include "core/rng.hpp"
#include "navigation_fixture.hpp"

namespace valvesim {
namespace {

using nav_test::Fixture;
using nav_test::MatX;
using nav_test::VecX;

// A vehicle (orientation fixed) commanded along a slowly varying acceleration that the filter
// is told of; the acceleration it gets is `effectiveness` times that (from fault_s on), plus a
// load nobody is told of and, on request, a push. The filter gets the DVL at 5 Hz and depth at
// 10 Hz; steps of 10 ms.
struct CommandedRun {
  static constexpr double kDt = 0.01;
  Fixture f;
  EkfSlam ekf;
  Vec3 p, v = Vec3::Zero();
  Rng rng;
  int k = 0;
  Vec3 load_W = Vec3(0.01, -0.008, 0.005);  // m/s^2
  double effectiveness = 1.0;
  double fault_s = 0.0;
  double push_s = -1.0;  // 0.3 m/s^2 for 2 s from push_s (none if negative)

  CommandedRun(const NavigationParams& nav, std::uint64_t seed)
      : f(nav_test::FixtureWith(nav)),
        ekf(f.nav, f.sensors, f.X_BC),
        p(f.p_WB),
        rng(seed, "commanded_run") {
    ekf.Initialize(0.0, p, v);
  }
  double t() const { return k * kDt; }
  static Vec3 Command(double t_s) {
    return 0.05 * Vec3(std::sin(0.7 * t_s), std::cos(0.5 * t_s), 0.5 * std::sin(0.3 * t_s));
  }
  void Step() {
    const double t0 = t();
    Vec3 a = (t0 >= fault_s ? effectiveness : 1.0) * Command(t0) + load_W;
    if (push_s >= 0.0 && t0 >= push_s && t0 < push_s + 2.0) a += Vec3(0.0, 0.3, 0.0);
    ++k;
    p += v * kDt + 0.5 * a * kDt * kDt;
    v += a * kDt;
    ekf.Predict(t(), Command(t0));
    if (k % 10 == 0) ekf.UpdateDepth(p.z() + rng.Normal(0.0, f.sensors.depth.noise_m));
    if (k % 20 != 0) return;
    const double s = f.sensors.dvl.velocity_noise_m_s;
    const Vec3 noise(rng.Normal(0.0, s), rng.Normal(0.0, s), rng.Normal(0.0, s));
    ekf.UpdateDvl(f.R_WB.transpose() * v + noise, f.R_WB);
  }
};

// Runs on for duration_s; the mean NEES of the velocity estimate after each DVL update.
double MeanVelocityNees(CommandedRun* run, double duration_s) {
  double sum = 0.0;
  int n = 0;
  const double end_s = run->t() + duration_s;
  while (run->t() < end_s) {
    run->Step();
    if (run->k % 20 != 0) continue;
    const Vec3 e = run->v - run->ekf.v_WB_W();
    sum += e.dot(run->ekf.cov_v_WB().ldlt().solve(e));
    ++n;
  }
  return sum / n;
}

NavigationParams ModelAided() {
  NavigationParams nav = nav_test::ConstantVelocityNavigation();
  nav.model_aided = true;
  return nav;
}

TEST(EkfModelCheck, ARightModelKeepsTheTrustThroughAnUnknownLoadAndAPush) {
  for (const std::uint64_t seed : {1, 2, 3}) {
    CommandedRun run(ModelAided(), seed);
    run.push_s = 200.0;
    while (run.t() < 600.0) run.Step();  // 10 min: 3000 DVL samples, 2976 full windows
    EXPECT_TRUE(run.ekf.model_trusted())
        << "seed " << seed << ": fault at " << run.ekf.model_fault()->t_s << " s";
    EXPECT_FALSE(run.ekf.model_fault().has_value());
  }
}

TEST(EkfModelCheck, AThrusterGivingHalfOfWhatItIsToldEndsTheTrust) {
  CommandedRun run(ModelAided(), 4);
  run.effectiveness = 0.5;
  run.fault_s = 30.0;
  while (run.t() < 30.0) run.Step();
  ASSERT_TRUE(run.ekf.model_trusted());
  while (run.t() < 60.0 && run.ekf.model_trusted()) run.Step();
  ASSERT_FALSE(run.ekf.model_trusted()) << "no fault found in 30 s";
  const EkfSlam::ModelCheck& c = *run.ekf.model_fault();
  std::printf("fault found %.1f s after it began: %.0f against a gate of %.0f over %d samples\n",
              c.t_s - run.fault_s, c.sum_d2, c.gate, c.window);
  EXPECT_EQ(c.window, NavigationParams{}.model_check_window);
  EXPECT_GT(c.sum_d2, c.gate);
  EXPECT_LT(c.t_s - run.fault_s, 15.0);
  // The disturbance is out of the filter: zero, and uncorrelated with the rest.
  EXPECT_EQ(run.ekf.d_WB_W(), Vec3::Zero());
  EXPECT_EQ(run.ekf.covariance().middleRows<3>(6).norm(), 0.0);
  EXPECT_EQ(run.ekf.covariance().middleCols<3>(6).norm(), 0.0);

  // From now on the prediction is the constant-velocity model of accel_psd_m2_s3, deaf to the
  // known input.
  EkfSlam copy = run.ekf;
  const VecX x0 = copy.state();
  const MatX P0 = copy.covariance();
  const double dt = 0.3;
  copy.Predict(copy.time_s() + dt, Vec3(0.4, -0.2, 0.1));
  const int n = static_cast<int>(x0.size());
  const Mat3 I = Mat3::Identity();
  MatX F = MatX::Identity(n, n);
  F.block<3, 3>(0, 3) = dt * I;
  const double q = run.f.nav.accel_psd_m2_s3;
  MatX Q = MatX::Zero(n, n);
  Q.block<3, 3>(0, 0) = q * std::pow(dt, 3) / 3.0 * I;
  Q.block<3, 3>(0, 3) = Q.block<3, 3>(3, 0) = q * dt * dt / 2.0 * I;
  Q.block<3, 3>(3, 3) = q * dt * I;
  EXPECT_LE((VecX(copy.state()) - F * x0).norm(), 1e-12);
  EXPECT_LE((MatX(copy.covariance()) - (F * P0 * F.transpose() + Q)).norm(), 1e-12);

  // ... and it is consistent again: over the next minute its velocity error matches its
  // covariance (mean NEES of 3 dof about 3), where the model-aided filter kept on the wrong
  // model is overconfident (below).
  const double nees = MeanVelocityNees(&run, 60.0);
  std::printf("velocity NEES after the fall-back: %.1f\n", nees);
  EXPECT_LT(nees, 6.0);
}

TEST(EkfModelCheck, WithoutTheCheckTheWrongModelIsKeptAndTheFilterIsOverconfident) {
  NavigationParams nav = ModelAided();
  nav.model_check_window = 0;
  CommandedRun run(nav, 4);
  run.effectiveness = 0.5;
  run.fault_s = 30.0;
  while (run.t() < 60.0) run.Step();
  const double nees = MeanVelocityNees(&run, 60.0);
  std::printf("velocity NEES with the wrong model kept: %.1f\n", nees);
  EXPECT_TRUE(run.ekf.model_trusted());
  EXPECT_FALSE(run.ekf.model_fault().has_value());
  EXPECT_GT(nees, 12.0);
}

TEST(EkfModelCheck, TheConstantVelocityFilterHasNoModelToDistrust) {
  CommandedRun run(nav_test::ConstantVelocityNavigation(), 5);
  run.effectiveness = 0.5;
  while (run.t() < 60.0) run.Step();
  EXPECT_FALSE(run.ekf.model_trusted());
  EXPECT_FALSE(run.ekf.model_fault().has_value());
}

}  // namespace
}  // namespace valvesim
