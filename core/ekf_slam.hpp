#pragma once
// The navigation module of the paper (Sec. III-B): an EKF-SLAM estimating the vehicle position
// and linear velocity in W and mapping the valve panel as a landmark, added to the state the
// first time it is detected (never before). Orientation and angular rate are not estimated:
// they come from the IMU and enter the filter as known inputs (with their noise, optionally).
//
// State (W axes, SI):  x = [p_WB_W (3), v_WB_W (3), (d_WB_W (3)), landmark_0 (4), ...]
//   d_WB_W only with model aiding (NavigationParams::model_aided): the acceleration of the loads
//   the vehicle model does not know, a random walk added to the known acceleration input;
//   a landmark is (p_WP_W (3), heading_rad (1)): the panel centre and the heading of z_P (the
//   panel is vertical, so one angle fixes R_WP; see PanelRotation).
// Measurements:
//   DVL     v_WB_B = R_WB^T v_WB_W                     (3)
//   depth   z_W    = p_WB_W.z                          (1)
//   panel   p_BP_B = R_WB^T (p_WP_W - p_WB_W), heading (4), from X_BC * X_CP of a detection.
// Every model is linear in the state for a given IMU orientation; the Jacobians are exact.
// Updates use the Joseph form and re-symmetrise; innovations are gated with a chi-square
// threshold on the squared Mahalanobis distance, and a sensor gated out several times in a row
// is re-acquired (NavigationParams::*_reacquire_after_rejections) so that a push the
// constant-velocity model did not foresee cannot lock the filter out for good. No heap allocation
// after construction: the state and covariance have a fixed maximum size (kMaxStateDim).
#include <array>
#include <optional>
#include <vector>

#include "core/chi_square.hpp"
#include "core/detection.hpp"
#include "core/frames.hpp"
#include "core/landmark_consensus.hpp"
#include "core/navigation_model.hpp"
#include "core/panel_measurement.hpp"
#include "core/panel_model.hpp"
#include "core/scenario.hpp"
#include "core/sensor_model.hpp"

namespace valvesim {

inline constexpr int kVehicleStateDim = 6;   // p_WB_W, v_WB_W
inline constexpr int kLandmarkStateDim = 4;  // p_WP_W, heading of z_P
inline constexpr int kMaxLandmarks = 4;
inline constexpr int kDisturbanceStateDim = 3;  // d_W, with model aiding
inline constexpr int kMaxStateDim =
    kVehicleStateDim + kDisturbanceStateDim + kMaxLandmarks * kLandmarkStateDim;

using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                  kMaxStateDim, kMaxStateDim>;

// ---- The filter --------------------------------------------------------------------------------

enum class UpdateResult {
  kAccepted,       // the measurement updated the state
  kRejected,       // gated out as an outlier (or a non-PD innovation covariance); state unchanged
  kInitialized,    // a panel detection added its landmark to the state
  kSkipped,        // nothing to do (no measurement, or no IMU orientation yet)
  kReacquired,     // applied after repeated rejections, with an inflated covariance (see params)
  kPending,        // a detection kept, before the landmark exists, until enough of them agree
  kReinitialized,  // the landmark was re-initialised from detections the filter kept rejecting
};
const char* UpdateResultName(UpdateResult result);

/// A landmark's estimate: the panel pose in W and the covariance of (p_WP_W, heading_rad).
struct LandmarkEstimate {
  Vec3 p_WP_W = Vec3::Zero();
  double heading_rad = 0.0;
  Mat4 cov = Mat4::Zero();
  Pose3 X_WP() const { return MakePose(PanelRotation(heading_rad), p_WP_W); }
};

class EkfSlam {
 public:
  /// The assumed sensor noise is the configured one (sensors), floored at a tiny positive
  /// value; X_BC is the camera mount (CameraParams::X_BC()).
  EkfSlam(const NavigationParams& nav, const SensorParams& sensors, const Pose3& X_BC);

  /// Starts the filter at time t_s with no landmark. cov: of (p_WB_W, v_WB_W), PD. The overload
  /// without cov uses nav.initial_position_std_m / initial_velocity_std_m_s.
  void Initialize(double t_s, const Vec3& p_WB_W, const Vec3& v_WB_W, const Mat6& cov);
  void Initialize(double t_s, const Vec3& p_WB_W, const Vec3& v_WB_W);
  bool initialized() const { return initialized_; }

  /// Propagates to t_s >= time_s() with the constant-velocity model plus a known acceleration
  /// input a_WB_W (held over the interval; zero when unknown) and, with model aiding, the
  /// estimated disturbance d_WB_W. Aborts if t_s < time_s().
  void Predict(double t_s, const Vec3& a_WB_W = Vec3::Zero());

  /// Updates at the current time. R_WB: the IMU orientation of the same instant.
  UpdateResult UpdateDvl(const Vec3& v_WB_B, const Mat3& R_WB);
  UpdateResult UpdateDepth(double z_W_m);
  /// Initialises landmark `landmark_id` in [0, kMaxLandmarks) from its first detection (no gate),
  /// then updates vehicle and landmark from every later one.
  UpdateResult UpdatePanel(const PanelDetection& detection, const Mat3& R_WB, int landmark_id = 0);
  /// Replaces landmark `landmark_id` (which must exist) by the one this detection implies, as if
  /// it were first seen now (its correlations with the vehicle rebuilt). kReinitialized.
  UpdateResult ReinitializeLandmark(const PanelDetection& detection, const Mat3& R_WB,
                                    int landmark_id = 0);
  /// The landmark a detection implies from the present vehicle estimate, with the covariance of
  /// the detection's own error (core/landmark_consensus.hpp).
  LandmarkCandidate PanelCandidate(const PanelDetection& detection, const Mat3& R_WB) const;

  double time_s() const { return t_s_; }
  int state_dim() const { return static_cast<int>(x_.size()); }
  const StateVector& state() const { return x_; }
  const StateMatrix& covariance() const { return P_; }
  Vec3 p_WB_W() const { return x_.segment<3>(0); }
  Vec3 v_WB_W() const { return x_.segment<3>(3); }
  Mat3 cov_p_WB() const { return P_.block<3, 3>(0, 0); }
  Mat3 cov_v_WB() const { return P_.block<3, 3>(3, 3); }
  /// The vehicle's part of the state: 6 (p, v), or 9 with the disturbance (model aiding);
  /// landmarks follow it.
  int vehicle_state_dim() const {
    return kVehicleStateDim + (disturbance_ ? kDisturbanceStateDim : 0);
  }
  /// Model aiding: whether the prediction still uses the known acceleration and the disturbance
  /// (NavigationParams::model_check_window). Once the DVL innovations have shown the model wrong
  /// it is false for good: the filter predicts with a constant velocity, d_WB_W = 0.
  bool model_trusted() const { return disturbance_ && model_trusted_; }
  /// The check that ended the trust: the window's summed squared distances and their gate.
  struct ModelCheck {
    double t_s = 0.0;
    double sum_d2 = 0.0;
    double gate = 0.0;
    int window = 0;
  };
  const std::optional<ModelCheck>& model_fault() const { return model_fault_; }
  /// While paused the DVL innovations are not checked against the model; the check starts
  /// afresh (an empty window) when it resumes.
  void PauseModelCheck(bool paused);
  /// The estimated disturbance acceleration (zero without model aiding), and its covariance.
  Vec3 d_WB_W() const { return disturbance_ ? Vec3(x_.segment<3>(6)) : Vec3::Zero(); }
  Mat3 cov_d_WB() const { return disturbance_ ? Mat3(P_.block<3, 3>(6, 6)) : Mat3::Zero(); }
  bool has_landmark(int landmark_id) const;
  /// Offset of the landmark in the state, or -1.
  int landmark_offset(int landmark_id) const;
  std::optional<LandmarkEstimate> landmark(int landmark_id) const;

  /// NEES of the vehicle position / a landmark against the truth.
  double NeesPosition(const Vec3& p_WB_W_true) const;
  double NeesLandmark(int landmark_id, const Vec3& p_WP_W_true, double heading_true_rad) const;

  /// Squared Mahalanobis distance of the last gated innovation, and the gates in use.
  double last_mahalanobis_sq() const { return last_d2_; }
  double detection_gate() const { return gate_detection_; }
  double dvl_gate() const { return gate_dvl_; }
  double depth_gate() const { return gate_depth_; }

 private:
  template <int M>
  UpdateResult Update(
      const Eigen::Matrix<double, M, 1>& innovation,
      const Eigen::Matrix<double, M, Eigen::Dynamic, Eigen::RowMajor, M, kMaxStateDim>& H,
      const Eigen::Matrix<double, M, M>& R, double gate);
  // Consecutive rejections of one sensor, and when the first of them happened.
  struct RejectionRun {
    int count = 0;
    double first_t_s = 0.0;
  };
  // After a rejection: true when this one must be re-acquired (the run is then reset).
  bool ShouldReacquire(RejectionRun* run, int reacquire_after);
  UpdateResult AddLandmark(const PanelMeasurement& m, const Mat3& R_WB, int landmark_id);
  // The landmark's block of the state and covariance from a measurement, at offset n (AddLandmark
  // after growing the state; ReinitializeLandmark in place).
  void SetLandmarkFromMeasurement(const PanelMeasurement& m, const Mat3& R_WB, int n);
  PanelMeasurement Measure(const PanelDetection& detection, const Mat3& R_WB) const;
  // Predict's model with the disturbance state: F = [I dt I dt^2/2 I; 0 I dt I; 0 0 I].
  void PredictWithDisturbance(double dt, const Vec3& a_WB_W);
  // Model aiding: a DVL innovation y (B axes, noise R) beyond the maneuver gate inflates the
  // covariance of (p, v, d) for an unknown acceleration since the last DVL sample.
  void AdaptToManeuver(const Vec3& y, const Mat3& R, const Mat3& R_WB);
  // Model aiding: adds the last DVL distance to the consistency window; past its gate, ends the
  // trust in the model (d and its correlations zeroed, constant-velocity prediction from now).
  void CheckModel();
  void CheckInitialized(const char* what) const;

  NavigationParams nav_;
  Pose3 X_BC_;
  double dvl_var_ = 0.0;
  double depth_var_ = 0.0;
  double imu_var_ = 0.0;
  double gate_detection_ = 0.0;
  double gate_dvl_ = 0.0;
  double gate_depth_ = 0.0;
  double gate_maneuver_ = 0.0;
  double last_dvl_t_s_ = 0.0;  // of the last DVL update, for AdaptToManeuver
  bool initialized_ = false;
  bool disturbance_ = false;   // d_WB_W in the state (model aiding)
  bool model_trusted_ = true;  // ... and used in the prediction (CheckModel)
  double gate_model_ = 0.0;
  std::vector<double> model_d2_;  // the last model_check_window DVL distances, a ring
  int model_d2_count_ = 0;        // DVL distances in the window since it was last emptied
  bool model_check_paused_ = false;
  std::optional<ModelCheck> model_fault_;
  double t_s_ = 0.0;
  double last_d2_ = 0.0;
  StateVector x_;
  StateMatrix P_;
  std::array<int, kMaxLandmarks> landmark_offset_{};
  RejectionRun dvl_rejections_;
  RejectionRun depth_rejections_;
  RejectionRun detection_rejections_;
};

}  // namespace valvesim
