// The model-aided filter's disturbance state d_WB_W (core/ekf_slam.hpp): its prediction against
// the discrete model written out, and a load the vehicle model does not know (a current on the
// hull, net buoyancy) estimated from the DVL and depth alone, consistently.
#include <gtest/gtest.h>

#include <algorithm>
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

NavigationParams ModelAided() {
  NavigationParams nav = nav_test::ConstantVelocityNavigation();
  nav.model_aided = true;
  nav.disturbance_psd_m2_s5 = 1e-6;
  return nav;
}

TEST(EkfDisturbance, TheStateGainsTheDisturbanceBeforeTheLandmarks) {
  Fixture f;
  f.nav = ModelAided();
  const EkfSlam ekf = f.Started();
  EXPECT_EQ(ekf.vehicle_state_dim(), kVehicleStateDim + kDisturbanceStateDim);
  EXPECT_EQ(ekf.landmark_offset(0), kVehicleStateDim + kDisturbanceStateDim);
  EXPECT_EQ(ekf.state_dim(), kVehicleStateDim + kDisturbanceStateDim + kLandmarkStateDim);
  // The prior: zero, with initial_disturbance_std_m_s2 per axis, not correlated at the start.
  EkfSlam fresh(f.nav, f.sensors, f.X_BC);
  fresh.Initialize(0.0, f.p_WB, f.v_WB);
  EXPECT_EQ(fresh.d_WB_W(), Vec3::Zero());
  const double var = std::pow(f.nav.initial_disturbance_std_m_s2, 2);
  EXPECT_LE((fresh.cov_d_WB() - var * Mat3::Identity()).norm(), 1e-18);
  EXPECT_EQ(fresh.covariance().block(0, 6, 6, 3).norm(), 0.0);
}

TEST(EkfDisturbance, PredictMatchesTheDiscreteModel) {
  Fixture f;
  f.nav = ModelAided();
  EkfSlam ekf = f.Started();
  // A disturbance estimate to carry, from a DVL sample off the prediction.
  ekf.UpdateDvl(f.R_WB.transpose() * (f.v_WB + Vec3(0.01, -0.02, 0.005)), f.R_WB);
  const VecX x0 = ekf.state();
  const MatX P0 = ekf.covariance();
  ASSERT_GT(x0.segment<3>(6).norm(), 0.0);
  const double dt = 0.37;
  const Vec3 a(0.1, -0.2, 0.05);
  ekf.Predict(ekf.time_s() + dt, a);
  const int n = static_cast<int>(x0.size());
  const Mat3 I = Mat3::Identity();
  MatX F = MatX::Identity(n, n);
  F.block<3, 3>(0, 3) = dt * I;
  F.block<3, 3>(0, 6) = 0.5 * dt * dt * I;
  F.block<3, 3>(3, 6) = dt * I;
  // White acceleration q on v; the random walk qd of d, integrated into v and p.
  const double q = f.nav.model_aided_accel_psd_m2_s3, qd = f.nav.disturbance_psd_m2_s5;
  MatX Q = MatX::Zero(n, n);
  Q.block<3, 3>(0, 0) = (q * std::pow(dt, 3) / 3.0 + qd * std::pow(dt, 5) / 20.0) * I;
  Q.block<3, 3>(0, 3) = Q.block<3, 3>(3, 0) = (q * dt * dt / 2.0 + qd * std::pow(dt, 4) / 8.0) * I;
  Q.block<3, 3>(3, 3) = (q * dt + qd * std::pow(dt, 3) / 3.0) * I;
  Q.block<3, 3>(0, 6) = Q.block<3, 3>(6, 0) = qd * std::pow(dt, 3) / 6.0 * I;
  Q.block<3, 3>(3, 6) = Q.block<3, 3>(6, 3) = qd * dt * dt / 2.0 * I;
  Q.block<3, 3>(6, 6) = qd * dt * I;
  VecX x1 = F * x0;
  x1.segment<3>(0) += 0.5 * dt * dt * a;
  x1.segment<3>(3) += dt * a;
  EXPECT_LE((VecX(ekf.state()) - x1).norm(), 1e-12);
  EXPECT_LE((MatX(ekf.covariance()) - (F * P0 * F.transpose() + Q)).norm(), 1e-12);
}

// The true vehicle (orientation fixed) driven by an acceleration its model does not know, with
// the filter fed the DVL at 5 Hz (and, on request, depth at 10 Hz), stepped at 100 Hz.
struct DvlRun {
  Fixture f;
  EkfSlam ekf;
  Vec3 p, v = Vec3::Zero();
  Rng rng;
  int k = 0;
  static constexpr double kDt = 0.01;

  DvlRun(const NavigationParams& nav, std::uint64_t seed)
      : f(nav_test::FixtureWith(nav)),
        ekf(f.nav, f.sensors, f.X_BC),
        p(f.p_WB),
        rng(seed, "dvl_run") {
    ekf.Initialize(0.0, p, v);
  }
  double t() const { return k * kDt; }
  // One step under the true acceleration a_W; the DVL update's result (kSkipped between samples).
  UpdateResult Step(const Vec3& a_W, bool depth = false) {
    ++k;
    p += v * kDt + 0.5 * a_W * kDt * kDt;
    v += a_W * kDt;
    ekf.Predict(t());
    if (depth && k % 10 == 0) {
      EXPECT_NE(ekf.UpdateDepth(p.z() + rng.Normal(0.0, f.sensors.depth.noise_m)),
                UpdateResult::kRejected);
    }
    if (k % 20 != 0) return UpdateResult::kSkipped;
    const double s = f.sensors.dvl.velocity_noise_m_s;
    const Vec3 noise(rng.Normal(0.0, s), rng.Normal(0.0, s), rng.Normal(0.0, s));
    return ekf.UpdateDvl(f.R_WB.transpose() * v + noise, f.R_WB);
  }
};

// A vehicle pushed by a constant load its model does not know (the known input is zero): the
// model-aided filter finds the load in d and keeps depth, velocity and d consistent with their
// covariance, with the small process noise that lets it smooth the DVL.
TEST(EkfDisturbance, AnUnknownConstantLoadIsEstimatedFromTheDvlAndDepth) {
  const Vec3 a_true(0.02, -0.015, 0.01);  // m/s^2: ~3.9 N on ~154 kg
  DvlRun run(ModelAided(), 7);
  const EkfSlam& ekf = run.ekf;
  double nees_sum = 0.0;
  int nees_n = 0;
  while (run.k < 6000) {  // 60 s
    ASSERT_NE(run.Step(a_true, /*depth=*/true), UpdateResult::kRejected) << run.k;
    if (run.k >= 3000 && run.k % 100 == 0) {  // the last 30 s, once a second
      Eigen::Matrix<double, 9, 1> e;
      e << run.p - ekf.p_WB_W(), run.v - ekf.v_WB_W(), a_true - ekf.d_WB_W();
      const Eigen::Matrix<double, 9, 9> P = ekf.covariance().topLeftCorner<9, 9>();
      // Horizontal position is unobserved (no landmark): leave it out of the consistency check.
      Eigen::Matrix<double, 7, 1> e7;
      e7 << e(2), e.segment<6>(3);
      Eigen::Matrix<double, 7, 7> P7;
      const int idx[7] = {2, 3, 4, 5, 6, 7, 8};
      for (int i = 0; i < 7; ++i)
        for (int j = 0; j < 7; ++j) P7(i, j) = P(idx[i], idx[j]);
      nees_sum += e7.dot(P7.ldlt().solve(e7));
      ++nees_n;
    }
  }
  // The load is found to within a few std of its estimate and a fraction of itself.
  const Vec3 d = ekf.d_WB_W();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d(i), a_true(i), 3.0 * std::sqrt(ekf.cov_d_WB()(i, i))) << i;
    EXPECT_NEAR(d(i), a_true(i), 0.3 * a_true.norm()) << i;
  }
  // Consistent: the mean NEES of 7 dof near 7 (the 95 % band of a mean over 30 correlated
  // samples is wide; an overconfident filter gives tens to hundreds).
  const double nees = nees_sum / nees_n;
  EXPECT_LT(nees, 14.0);
  EXPECT_GT(nees, 1.5);
}

// A push the model does not know (0.3 m/s^2 for 2 s, ~50 N on the vehicle): the DVL innovation
// crosses the maneuver gate and the filter follows the push; with that adaptation off, the
// small process noise of model aiding leaves the velocity estimate lagging, caught up only by the
// DVL gate's re-acquisitions. The RMS velocity error after each DVL update, from the push's start
// to 4 s after its end.
double VelocityErrorRmsUnderAPush(double maneuver_gate_probability) {
  NavigationParams nav = ModelAided();
  nav.maneuver_gate_probability = maneuver_gate_probability;
  nav.model_check_window = 0;  // the lagging filter would fall back (ekf_model_check_test)
  DvlRun run(nav, 9);
  double sum2 = 0.0;
  int n = 0;
  while (run.k < 2000) {  // 20 s; the push from 10 to 12 s
    const double t = run.t() + DvlRun::kDt;
    const Vec3 a = t > 10.0 && t <= 12.0 ? Vec3(0.0, 0.3, 0.0) : Vec3::Zero();
    if (run.Step(a) != UpdateResult::kSkipped && run.t() > 10.0 && run.t() <= 16.0) {
      sum2 += (run.ekf.v_WB_W() - run.v).squaredNorm();
      ++n;
    }
  }
  return std::sqrt(sum2 / n);
}

TEST(EkfDisturbance, APushIsFollowedOnceItsInnovationCrossesTheManeuverGate) {
  const double adapted = VelocityErrorRmsUnderAPush(NavigationParams{}.maneuver_gate_probability);
  const double lagging = VelocityErrorRmsUnderAPush(1.0 - 1e-12);  // a gate never crossed
  std::printf("velocity error RMS under the push: %.1f mm/s adapted, %.1f mm/s without\n",
              1e3 * adapted, 1e3 * lagging);
  // 0.3 m/s^2 over one DVL period (0.2 s) is 60 mm/s; the DVL's noise is 10 mm/s.
  EXPECT_LT(adapted, 0.02);
  EXPECT_GT(lagging, 1.5 * adapted);
}

}  // namespace
}  // namespace valvesim
