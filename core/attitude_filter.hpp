#pragma once
// The attitude filter of the navigation module (docs/architecture.md, "Navigation"): the IMU's
// orientation samples carry white noise (sensors.imu.orientation_noise_deg, 0.1 deg per axis at
// 100 Hz), while its angular rate is far quieter over a short time (0.05 deg/s per axis: over
// 0.01 s, 5e-4 deg). Used raw, that noise moves the vehicle pose every controller tick by
// ~1.5 mm at the arm's reach (0.1 deg over ~0.8 m), and the arm chases it. A complementary
// filter, as an AHRS does, keeps the low frequencies of the orientation samples and the high
// ones of the integrated rate:
//   R_pred = R_prev * Exp(w_B dt)                        (gyro, body axes; w: mean of the
//                                                         previous and the present sample)
//   R      = Exp(k Log(R_meas R_pred^T)) * R_pred,  k = 1 - exp(-dt / time_constant_s)
// (the correction a rotation vector in W, as the IMU's noise is). time_constant_s = 0 passes
// the samples through unfiltered.
//
// Per axis, to first order, the error is e_n = (1-k)(e_{n-1} + g_n dt) + k o_n (o: orientation
// noise, g: rate noise), whose steady-state variance is
//   (k^2 s_o^2 + (1-k)^2 s_g^2 dt^2) / (1 - (1-k)^2)  (SteadyStateStd_rad).
#include "core/frames.hpp"
#include "core/sensor_model.hpp"

namespace valvesim {

class AttitudeFilter {
 public:
  /// time_constant_s >= 0 (0: no filtering).
  explicit AttitudeFilter(double time_constant_s);

  /// Takes a fresh IMU sample (times must not decrease) and returns it with the filtered
  /// orientation; the angular rate is the measured one.
  ImuSample Update(const ImuSample& measured);

  /// The filter's steady-state orientation error std per axis, rad, for samples every dt_s
  /// with these noise std (orientation, rad; rate, rad/s). With time_constant_s = 0, the
  /// orientation noise itself.
  double SteadyStateStd_rad(double dt_s, double orientation_std_rad, double rate_std_rad_s) const;

 private:
  double time_constant_s_;
  bool started_ = false;
  double t_s_ = 0.0;
  Eigen::Quaterniond q_WB_ = Eigen::Quaterniond::Identity();
  Vec3 w_WB_B_ = Vec3::Zero();  // the previous sample's rate
};

}  // namespace valvesim
