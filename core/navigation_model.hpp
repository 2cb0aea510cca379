#pragma once
// Parameters of the navigation filter (core/ekf_slam.hpp): process noise, initial uncertainty,
// outlier gates and the valve-angle bookkeeping. The sensor noise the filter assumes is the
// configured sensor noise (core/sensor_model.hpp), times the scale factors here.
#include "core/serialize.hpp"

namespace valvesim {

struct NavigationParams {
  // Constant-velocity model driven by white acceleration noise of this power spectral density
  // per W axis: over dt, Q = psd * [dt^3/3, dt^2/2; dt^2/2, dt]. Without model aiding only.
  double accel_psd_m2_s3 = 0.01;
  // Model-aided prediction (core/commanded_acceleration.hpp): the filter predicts with the
  // acceleration the commanded thrust and the damping give the vehicle model, plus a disturbance
  // acceleration d_WB_W that is part of the state: the loads the model does not know (a current
  // on the hull, net buoyancy, a trim), estimated online as a random walk of PSD
  // disturbance_psd_m2_s5 from a prior of initial_disturbance_std_m_s2 per axis. What the model
  // misses faster than that (the arm's reaction) is white process noise of
  // model_aided_accel_psd_m2_s3; a push is caught by the DVL gate's re-acquisition.
  bool model_aided = false;
  double model_aided_accel_psd_m2_s3 = 1e-5;
  double disturbance_psd_m2_s5 = 1e-6;
  double initial_disturbance_std_m_s2 = 0.05;
  // A DVL innovation beyond this chi-square quantile (3 dof) is a maneuver the model did not
  // foresee (a push): the disturbance's covariance takes the acceleration it implies
  // (EkfSlam::AdaptToManeuver), so the estimate follows the push rather than lag it.
  double maneuver_gate_probability = 0.999;
  // Model aiding trusts the thrusters to do what they are told. The filter checks that trust on
  // its DVL innovations: when the sum of their squared Mahalanobis distances over the last
  // model_check_window samples exceeds the model_check_probability quantile of chi-square with
  // 3 x model_check_window dof (a consistent filter's innovations are white with the covariance
  // it predicts), the model is wrong in a way the disturbance state cannot follow (a dead or
  // weak thruster the controller is not told of) and the filter falls back to the
  // constant-velocity model, accel_psd_m2_s3, for the rest of the run (EkfSlam::model_trusted).
  // 0: never.
  int model_check_window = 25;
  double model_check_probability = 0.99999;
  // The attitude filter (core/attitude_filter.hpp) on the IMU's orientation samples: time
  // constant of the complementary filter that takes the orientation's low frequencies and the
  // integrated rate's high ones, s (0: the samples used raw).
  double attitude_time_constant_s = 0.0;
  // The initial fix (Sensors::InitialFix): position and velocity std per axis.
  double initial_position_std_m = 0.01;
  double initial_velocity_std_m_s = 0.02;
  // Chi-square gates on the squared Mahalanobis distance of each innovation: an update whose
  // distance exceeds the `probability` quantile of its dimension is rejected as an outlier.
  double detection_gate_probability = 0.999;  // 4 dof: panel position in B + heading
  double dvl_gate_probability = 0.9999;       // 3 dof
  double depth_gate_probability = 0.9999;     // 1 dof
  // Re-acquisition after a disturbance the constant-velocity model cannot follow (a push): when
  // a sensor's innovations have been gated out this many times in a row, the next one is
  // applied after inflating the covariance of the states it observes by the innovation itself
  // (for the DVL, as a velocity jump at the first rejection). 0: never (a pure gate).
  int dvl_reacquire_after_rejections = 1;
  int depth_reacquire_after_rejections = 3;
  int detection_reacquire_after_rejections = 10;
  // The panel landmark: added once this many detections in a row agree on where the panel is
  // (one outlier must not become the map), and re-initialised from detections the filter
  // rejected this many times in a row while they agreed with one another (0: never).
  int landmark_init_detections = 3;
  int landmark_reinit_after_rejections = 5;
  // Factor on the detections' own covariance (vision's PnP covariance may be optimistic).
  double detection_cov_scale = 1.0;
  // Whether the filter adds the IMU orientation noise to the DVL and detection covariances.
  bool model_imu_orientation_noise = true;
  // Measured handle angles (PanelDetection::valve_angle_rad): assumed noise, and the prior on
  // the scenario's initial angles before any measurement.
  double valve_angle_std_deg = 2.0;
  double initial_valve_angle_std_deg = 5.0;
  double valve_angle_drift_deg_per_sqrt_s = 2.0;  // random walk of a handle between measurements
  double valve_angle_gate_sigma = 3.0;            // innovations beyond this many std are outliers
  int valve_angle_reset_after = 5;                // ... unless this many agree in a row
  // Camera ticks without an accepted detection before the panel counts as lost.
  int lost_after_missed_ticks = 5;

  /// The white-acceleration PSD the filter's prediction uses.
  double process_accel_psd_m2_s3() const {
    return model_aided ? model_aided_accel_psd_m2_s3 : accel_psd_m2_s3;
  }

  template <class A>
  void Serialize(A* a) {
    a->Visit("accel_psd_m2_s3", &accel_psd_m2_s3,
             {.doc = "white-acceleration PSD of the constant-velocity model per axis (without "
                     "model_aided), m^2/s^3",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("model_aided", &model_aided,
             {.doc = "predict with the acceleration of the commanded thrust and the damping, "
                     "plus an estimated disturbance, instead of a constant velocity"});
    a->Visit("model_aided_accel_psd_m2_s3", &model_aided_accel_psd_m2_s3,
             {.doc = "model-aided: white-acceleration PSD of what the model misses, per axis, "
                     "m^2/s^3",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("disturbance_psd_m2_s5", &disturbance_psd_m2_s5,
             {.doc = "model-aided: random-walk PSD of the disturbance acceleration the filter "
                     "estimates (unknown loads), per axis, m^2/s^5",
              .min = 0.0});
    a->Visit("initial_disturbance_std_m_s2", &initial_disturbance_std_m_s2,
             {.doc = "model-aided: prior std of the disturbance acceleration per axis, m/s^2",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit("maneuver_gate_probability", &maneuver_gate_probability,
             {.doc = "model-aided: chi-square quantile (3 dof) of a DVL innovation beyond which "
                     "the disturbance covariance takes the acceleration it implies",
              .min = 0.0,
              .max = 1.0,
              .exclusive_min = true,
              .exclusive_max = true});
    a->Visit("model_check_window", &model_check_window,
             {.doc = "model-aided: DVL samples over which the innovations' consistency is checked; "
                     "past its gate the filter falls back to the constant-velocity model (0: "
                     "never)",
              .min = 0,
              .max = 1000});
    a->Visit("model_check_probability", &model_check_probability,
             {.doc = "model-aided: chi-square quantile (3 x model_check_window dof) of the "
                     "window's summed squared innovation distances beyond which the model is "
                     "not trusted",
              .min = 0.0,
              .max = 1.0,
              .exclusive_min = true,
              .exclusive_max = true});
    a->Visit("attitude_time_constant_s", &attitude_time_constant_s,
             {.doc = "complementary filter on the IMU orientation (integrated rate at high "
                     "frequencies), time constant, s (0: raw samples)",
              .min = 0.0,
              .max = 100.0});
    a->Visit("initial_position_std_m", &initial_position_std_m,
             {.doc = "initial fix: position std per axis, m", .min = 0.0, .exclusive_min = true});
    a->Visit("initial_velocity_std_m_s", &initial_velocity_std_m_s,
             {.doc = "initial fix: velocity std per axis, m/s", .min = 0.0, .exclusive_min = true});
    a->Visit("detection_gate_probability", &detection_gate_probability,
             {.doc = "chi-square gate on panel detections (4 dof), probability",
              .min = 0.0,
              .max = 1.0,
              .exclusive_min = true,
              .exclusive_max = true});
    a->Visit("dvl_gate_probability", &dvl_gate_probability,
             {.doc = "chi-square gate on DVL samples (3 dof), probability",
              .min = 0.0,
              .max = 1.0,
              .exclusive_min = true,
              .exclusive_max = true});
    a->Visit("depth_gate_probability", &depth_gate_probability,
             {.doc = "chi-square gate on depth samples (1 dof), probability",
              .min = 0.0,
              .max = 1.0,
              .exclusive_min = true,
              .exclusive_max = true});
    a->Visit("dvl_reacquire_after_rejections", &dvl_reacquire_after_rejections,
             {.doc = "consecutive DVL rejections before the next is forced in with an inflated "
                     "covariance (0: never)",
              .min = 0});
    a->Visit("depth_reacquire_after_rejections", &depth_reacquire_after_rejections,
             {.doc = "the same for depth (0: never)", .min = 0});
    a->Visit("detection_reacquire_after_rejections", &detection_reacquire_after_rejections,
             {.doc = "the same for panel detections (0: never)", .min = 0});
    a->Visit("landmark_init_detections", &landmark_init_detections,
             {.doc = "detections in a row that must agree (chi-square at "
                     "detection_gate_probability) before the panel landmark is added",
              .min = 1,
              .max = 16});
    a->Visit("landmark_reinit_after_rejections", &landmark_reinit_after_rejections,
             {.doc = "rejected detections in a row, agreeing with one another, that re-initialise "
                     "the panel landmark on them (0: never)",
              .min = 0,
              .max = 16});
    a->Visit("detection_cov_scale", &detection_cov_scale,
             {.doc = "factor on each detection's covariance", .min = 0.0, .exclusive_min = true});
    a->Visit("model_imu_orientation_noise", &model_imu_orientation_noise,
             {.doc = "add the IMU orientation noise to the DVL and detection covariances"});
    a->Visit(
        "valve_angle_std_deg", &valve_angle_std_deg,
        {.doc = "assumed std of a measured handle angle, deg", .min = 0.0, .exclusive_min = true});
    a->Visit("initial_valve_angle_std_deg", &initial_valve_angle_std_deg,
             {.doc = "std of the scenario's initial handle angles before a measurement, deg",
              .min = 0.0,
              .exclusive_min = true});
    a->Visit(
        "valve_angle_drift_deg_per_sqrt_s", &valve_angle_drift_deg_per_sqrt_s,
        {.doc = "random-walk std of a handle angle between measurements, deg/sqrt(s)", .min = 0.0});
    a->Visit("valve_angle_gate_sigma", &valve_angle_gate_sigma,
             {.doc = "a measured handle angle farther than this many innovation std from the "
                     "estimate is dropped as an outlier",
              .min = 1.0});
    a->Visit("valve_angle_reset_after", &valve_angle_reset_after,
             {.doc = "outliers in a row, agreeing with one another, that re-initialise the "
                     "handle angle on them",
              .min = 1});
    a->Visit(
        "lost_after_missed_ticks", &lost_after_missed_ticks,
        {.doc = "camera ticks without an accepted detection before the panel is lost", .min = 1});
  }
};

}  // namespace valvesim
