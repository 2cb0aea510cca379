// The attitude filter (core/attitude_filter.hpp): samples passed through without a time
// constant; the gyro followed without lag; the orientation noise reduced to the steady-state
// std it predicts (against Monte Carlo).
#include "core/attitude_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.hpp"

namespace valvesim {
namespace {

constexpr double kDt = 0.01;  // the IMU's 100 Hz

Mat3 Exp(const Vec3& v) {
  const double a = v.norm();
  return a == 0.0 ? Mat3::Identity() : Mat3(Eigen::AngleAxisd(a, v / a).toRotationMatrix());
}

// Rotation vector of R_a R_b^T (the error in W, as the IMU's noise is).
Vec3 ErrorW(const Mat3& R_a, const Mat3& R_b) {
  const Eigen::AngleAxisd aa(Mat3(R_a * R_b.transpose()));
  return aa.angle() * aa.axis();
}

// A vehicle turning at a constant body rate w_B from R0, sampled every kDt with white noise
// (orientation: a rotation vector in W of std so; rate: std sg per axis).
struct Imu {
  Mat3 R0 = RotationFromRpy(0.03, -0.02, 0.7);
  Vec3 w_B = Vec3::Zero();
  double so = DegToRad(0.1), sg = DegToRad(0.05);
  Rng rng{3, "imu"};
  Mat3 Truth(int k) const { return R0 * Exp(w_B * (k * kDt)); }
  ImuSample Sample(int k) {
    const Vec3 n(rng.Normal(0.0, so), rng.Normal(0.0, so), rng.Normal(0.0, so));
    const Vec3 g(rng.Normal(0.0, sg), rng.Normal(0.0, sg), rng.Normal(0.0, sg));
    return {.t_s = k * kDt, .R_WB = Exp(n) * Truth(k), .w_WB_B = w_B + g};
  }
};

TEST(AttitudeFilter, WithoutATimeConstantTheSamplesPassThrough) {
  AttitudeFilter filter(0.0);
  Imu imu;
  for (int k = 0; k < 50; ++k) {
    const ImuSample s = imu.Sample(k);
    const ImuSample out = filter.Update(s);
    EXPECT_EQ(out.R_WB, s.R_WB);
    EXPECT_EQ(out.w_WB_B, s.w_WB_B);
    EXPECT_EQ(out.t_s, s.t_s);
  }
  EXPECT_DOUBLE_EQ(filter.SteadyStateStd_rad(kDt, 0.002, 0.001), 0.002);
}

TEST(AttitudeFilter, ANoiselessTurnIsFollowedWithoutLag) {
  AttitudeFilter filter(1.0);
  Imu imu;
  imu.so = imu.sg = 0.0;
  imu.w_B = Vec3(0.02, -0.01, 0.3);  // a yaw turn at 17 deg/s with some roll and pitch
  double worst = 0.0;
  for (int k = 0; k <= 500; ++k) {
    worst = std::max(worst, ErrorW(filter.Update(imu.Sample(k)).R_WB, imu.Truth(k)).norm());
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(AttitudeFilter, TheNoiseFallsToThePredictedSteadyStateStd) {
  const double tau = 1.0;
  AttitudeFilter filter(tau);
  Imu imu;
  imu.w_B = Vec3(0.0, 0.0, 0.05);
  std::vector<double> sum2(3, 0.0);
  int n = 0;
  for (int k = 0; k < 200000; ++k) {  // 2000 s, sampled past 10 time constants
    const Vec3 e = ErrorW(filter.Update(imu.Sample(k)).R_WB, imu.Truth(k));
    if (k * kDt < 10.0 * tau) continue;
    for (int i = 0; i < 3; ++i) sum2[i] += e(i) * e(i);
    ++n;
  }
  const double predicted = filter.SteadyStateStd_rad(kDt, imu.so, imu.sg);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::sqrt(sum2[i] / n), predicted, 0.1 * predicted) << i;
  // About a tenth of the raw samples' noise with these sensors.
  EXPECT_LT(predicted, 0.15 * imu.so);
}

TEST(AttitudeFilter, ANegativeTimeConstantIsRefused) {
  EXPECT_THROW(AttitudeFilter(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace valvesim
