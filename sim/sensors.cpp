#include "sim/sensors.hpp"

#include <cmath>

namespace valvesim {

Vec3 NormalVec3(Rng& rng, double stddev) {
  const double x = rng.Normal(0.0, stddev);
  const double y = rng.Normal(0.0, stddev);
  const double z = rng.Normal(0.0, stddev);
  return Vec3(x, y, z);
}

Mat3 RotationFromVector(const Vec3& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Mat3::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Sensors::Sensors(const Scenario& s)
    : params_(s.sensors),
      dt_s_(s.sim.physics_dt_s),
      initial_position_std_m_(s.navigation.initial_position_std_m),
      initial_velocity_std_m_s_(s.navigation.initial_velocity_std_m_s),
      imu_period_(StepsPerPeriod(s.sim.physics_dt_s, s.sensors.imu.rate_hz)),
      dvl_period_(StepsPerPeriod(s.sim.physics_dt_s, s.sensors.dvl.rate_hz)),
      depth_period_(StepsPerPeriod(s.sim.physics_dt_s, s.sensors.depth.rate_hz)),
      imu_rng_(s.seed, "imu"),
      dvl_rng_(s.seed, "dvl"),
      depth_rng_(s.seed, "depth"),
      fix_rng_(s.seed, "initial_fix") {}

ImuSample Sensors::SampleImu(double t_s, const VehicleState& truth) {
  const ImuParams& p = params_.imu;
  const Mat3& R_WB = truth.X_WB.linear();
  ImuSample imu;
  imu.t_s = t_s;
  // Measured = exp(-dphi) * true, so that true = exp(dphi) * measured as the filter assumes.
  const Vec3 dphi_W = NormalVec3(imu_rng_, DegToRad(p.orientation_noise_deg));
  imu.R_WB = RotationFromVector(-dphi_W) * R_WB;
  imu.w_WB_B =
      R_WB.transpose() * truth.w_WB_W + NormalVec3(imu_rng_, DegToRad(p.angular_rate_noise_deg_s));
  return imu;
}

void Sensors::Sample(std::int64_t step, const VehicleState& truth, SensorReadings* out) {
  const double t_s = static_cast<double>(step) * dt_s_;
  out->imu.reset();
  out->dvl.reset();
  out->depth.reset();
  if (step % imu_period_ == 0) out->imu = SampleImu(t_s, truth);
  if (step % dvl_period_ == 0) {
    // The dropout draw comes first and always, so the noise sequence does not depend on it.
    const bool dropped = dvl_rng_.Uniform() < params_.dvl.dropout_probability;
    const Vec3 noise = NormalVec3(dvl_rng_, params_.dvl.velocity_noise_m_s);
    if (!dropped) {
      out->dvl = DvlSample{t_s, truth.X_WB.linear().transpose() * truth.v_WB_W + noise};
    }
  }
  if (step % depth_period_ == 0) {
    out->depth = DepthSample{
        t_s, truth.X_WB.translation().z() + depth_rng_.Normal(0.0, params_.depth.noise_m)};
  }
}

InitialFix Sensors::MakeInitialFix(std::int64_t step, const VehicleState& truth) {
  InitialFix fix;
  fix.t_s = static_cast<double>(step) * dt_s_;
  fix.p_WB_W = truth.X_WB.translation() + NormalVec3(fix_rng_, initial_position_std_m_);
  fix.v_WB_W = truth.v_WB_W + NormalVec3(fix_rng_, initial_velocity_std_m_s_);
  return fix;
}

}  // namespace valvesim
