// Sensors: rates and time stamps, noise statistics against the configured stds, dropouts,
// the initial fix, determinism and the independence of the streams.
#include "sim/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace valvesim {
namespace {

VehicleState MovingTruth(double t) {
  VehicleState s;
  s.X_WB = MakePose(RotationFromRpy(0.05 * std::sin(t), -0.03, 0.3 + 0.1 * t),
                    Vec3(0.1 * t, -0.2, 5.0 + 0.05 * std::sin(t)));
  s.v_WB_W = Vec3(0.1, 0.02 * std::cos(t), 0.05 * std::cos(t));
  s.w_WB_W = Vec3(0.01, -0.02, 0.1);
  return s;
}

Vec3 RotationError(const Mat3& R_true, const Mat3& R_meas) {
  const Eigen::AngleAxisd aa(R_true * R_meas.transpose());  // exp(dphi) in W
  return aa.angle() * aa.axis();
}

TEST(Sensors, EachSensorSamplesAtItsOwnRateWithTimeStamps) {
  Scenario s;
  Sensors sensors(s);
  EXPECT_EQ(sensors.imu_period(), 10);
  EXPECT_EQ(sensors.dvl_period(), 200);
  EXPECT_EQ(sensors.depth_period(), 100);
  SensorReadings r;
  int imu = 0, dvl = 0, depth = 0;
  for (std::int64_t step = 0; step < 1000; ++step) {
    sensors.Sample(step, MovingTruth(step * 1e-3), &r);
    if (r.imu) {
      ++imu;
      EXPECT_EQ(step % 10, 0);
      EXPECT_DOUBLE_EQ(r.imu->t_s, step * 1e-3);
    }
    if (r.dvl) {
      ++dvl;
      EXPECT_DOUBLE_EQ(r.dvl->t_s, step * 1e-3);
    }
    if (r.depth) {
      ++depth;
      EXPECT_EQ(step % 100, 0);
    }
  }
  EXPECT_EQ(imu, 100);
  EXPECT_EQ(dvl, 5);
  EXPECT_EQ(depth, 10);
}

TEST(Sensors, NoiseMatchesTheConfiguredStandardDeviations) {
  Scenario s;
  s.sensors.imu.rate_hz = 1000.0;
  s.sensors.dvl.rate_hz = 1000.0;
  s.sensors.depth.rate_hz = 1000.0;
  s.sensors.imu.orientation_noise_deg = 0.5;
  Sensors sensors(s);
  SensorReadings r;
  const int n = 20000;
  Vec3 sum_rot = Vec3::Zero(), sum2_rot = Vec3::Zero(), sum2_rate = Vec3::Zero();
  Vec3 sum_dvl = Vec3::Zero(), sum2_dvl = Vec3::Zero();
  double sum2_depth = 0.0;
  for (int step = 0; step < n; ++step) {
    const VehicleState truth = MovingTruth(step * 1e-3);
    sensors.Sample(step, truth, &r);
    ASSERT_TRUE(r.imu && r.dvl && r.depth);
    const Mat3& R = truth.X_WB.linear();
    const Vec3 e_rot = RotationError(R, r.imu->R_WB);
    sum_rot += e_rot;
    sum2_rot += e_rot.cwiseAbs2();
    sum2_rate += (r.imu->w_WB_B - R.transpose() * truth.w_WB_W).cwiseAbs2();
    const Vec3 e_dvl = r.dvl->v_WB_B - R.transpose() * truth.v_WB_W;
    sum_dvl += e_dvl;
    sum2_dvl += e_dvl.cwiseAbs2();
    sum2_depth += std::pow(r.depth->z_W_m - truth.X_WB.translation().z(), 2);
  }
  const auto near_std = [n](double sum2, double expected) {
    EXPECT_NEAR(std::sqrt(sum2 / n), expected, 0.03 * expected);
  };
  for (int i = 0; i < 3; ++i) {
    near_std(sum2_rot(i), DegToRad(0.5));
    near_std(sum2_rate(i), DegToRad(s.sensors.imu.angular_rate_noise_deg_s));
    near_std(sum2_dvl(i), s.sensors.dvl.velocity_noise_m_s);
    EXPECT_NEAR(sum_rot(i) / n, 0.0, 4.0 * DegToRad(0.5) / std::sqrt(n));  // unbiased
    EXPECT_NEAR(sum_dvl(i) / n, 0.0, 4.0 * s.sensors.dvl.velocity_noise_m_s / std::sqrt(n));
  }
  near_std(sum2_depth, s.sensors.depth.noise_m);
}

TEST(Sensors, DvlDropsOutAtTheConfiguredRate) {
  Scenario s;
  s.sensors.dvl.rate_hz = 1000.0;
  s.sensors.dvl.dropout_probability = 0.3;
  Sensors sensors(s);
  SensorReadings r;
  int missing = 0;
  const int n = 10000;
  for (int step = 0; step < n; ++step) {
    sensors.Sample(step, MovingTruth(0.0), &r);
    missing += !r.dvl;
  }
  // Binomial: std = sqrt(n p (1-p)) = 46.
  EXPECT_NEAR(missing, 0.3 * n, 4 * 46);
}

TEST(Sensors, InitialFixNoiseMatchesTheFilterPrior) {
  double sum2_p = 0.0, sum2_v = 0.0;
  const int n = 3000;
  for (int seed = 0; seed < n; ++seed) {
    Scenario s;
    s.seed = static_cast<std::uint64_t>(seed);
    Sensors sensors(s);
    const VehicleState truth = MovingTruth(0.0);
    const InitialFix fix = sensors.MakeInitialFix(0, truth);
    sum2_p += (fix.p_WB_W - truth.X_WB.translation()).squaredNorm();
    sum2_v += (fix.v_WB_W - truth.v_WB_W).squaredNorm();
  }
  const NavigationParams nav;
  EXPECT_NEAR(std::sqrt(sum2_p / (3 * n)), nav.initial_position_std_m,
              0.05 * nav.initial_position_std_m);
  EXPECT_NEAR(std::sqrt(sum2_v / (3 * n)), nav.initial_velocity_std_m_s,
              0.05 * nav.initial_velocity_std_m_s);
}

TEST(Sensors, SameSeedSameSamplesAndStreamsAreIndependent) {
  Scenario a;
  a.seed = 42;
  Scenario b = a;
  b.sensors.dvl.velocity_noise_m_s = 0.5;  // changes the DVL only
  b.sensors.dvl.dropout_probability = 0.5;
  Scenario c = a;
  c.seed = 43;
  Sensors sa(a), sa2(a), sb(b), sc(c);
  SensorReadings ra, ra2, rb, rc;
  bool any_difference_c = false;
  for (int step = 0; step < 2000; ++step) {
    const VehicleState truth = MovingTruth(step * 1e-3);
    sa.Sample(step, truth, &ra);
    sa2.Sample(step, truth, &ra2);
    sb.Sample(step, truth, &rb);
    sc.Sample(step, truth, &rc);
    ASSERT_EQ(ra.imu.has_value(), rb.imu.has_value());
    if (ra.imu) {
      EXPECT_EQ(ra.imu->R_WB, ra2.imu->R_WB);
      EXPECT_EQ(ra.imu->R_WB, rb.imu->R_WB);
      EXPECT_EQ(ra.imu->w_WB_B, rb.imu->w_WB_B);
      any_difference_c |= ra.imu->R_WB != rc.imu->R_WB;
    }
    if (ra.dvl) {
      EXPECT_EQ(ra.dvl->v_WB_B, ra2.dvl->v_WB_B);
    }
    if (ra.depth) {
      EXPECT_EQ(ra.depth->z_W_m, rb.depth->z_W_m);
    }
  }
  EXPECT_TRUE(any_difference_c);
}

}  // namespace
}  // namespace valvesim
