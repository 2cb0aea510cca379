#pragma once
// The navigation module of the paper (Sec. III-B): an EKF-SLAM estimating the vehicle position
// and linear velocity in W and mapping the valve panel as a landmark, added to the state the
// first time it is detected (never before). Orientation and angular rate are not estimated:
// they come from the IMU and enter the filter as known inputs (with their noise, optionally).
//
// State (W axes, SI):  x = [p_WB_W (3), v_WB_W (3), landmark_0 (4), landmark_1 (4), ...]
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

#include "core/detection.hpp"
#include "core/frames.hpp"
#include "core/landmark_consensus.hpp"
#include "core/navigation_model.hpp"
#include "core/panel_model.hpp"
#include "core/scenario.hpp"
#include "core/sensor_model.hpp"

namespace valvesim {

inline constexpr int kVehicleStateDim = 6;   // p_WB_W, v_WB_W
inline constexpr int kLandmarkStateDim = 4;  // p_WP_W, heading of z_P
inline constexpr int kMaxLandmarks = 4;
inline constexpr int kMaxStateDim = kVehicleStateDim + kMaxLandmarks * kLandmarkStateDim;

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;
using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using StateMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                  kMaxStateDim, kMaxStateDim>;

// ---- Statistics ------------------------------------------------------------------------------

/// P(X <= x) for X ~ chi-square with `dof` >= 1 degrees of freedom.
double ChiSquareCdf(double x, int dof);
/// The x with ChiSquareCdf(x, dof) = probability, probability in (0, 1). Not for the hot path.
double ChiSquareQuantile(double probability, int dof);
/// Normalised estimation error squared e^T P^-1 e of an error e with covariance P (PD).
template <int N>
double Nees(const Eigen::Matrix<double, N, 1>& error, const Eigen::Matrix<double, N, N>& cov) {
  return error.dot(cov.llt().solve(error));
}

// ---- Panel geometry and the detection measurement ---------------------------------------------

/// R_WP of a vertical panel whose z_P points at `heading_rad` (from north towards east), y_P
/// down: equal to PanelParams::R_WP() at heading_deg = RadToDeg(heading_rad).
Mat3 PanelRotation(double heading_rad);
/// Heading of the horizontal projection of z_P = R_WP.col(2) (its tilt is ignored).
double PanelHeading(const Mat3& R_WP);

/// A panel detection turned into the filter's measurement, with the covariance of its error.
struct PanelMeasurement {
  Vec4 z = Vec4::Zero();  // p_BP_B (m), heading of z_P in W (rad)
  Mat4 R = Mat4::Identity();
};

/// Measurement from a detection (X_CP and its cov_CP, core/detection.hpp), the camera mount X_BC
/// and the IMU orientation R_WB. R maps cov_CP (times cov_scale) and an isotropic IMU rotation
/// noise of variance imu_orientation_var_rad2 (0: none) to first order.
PanelMeasurement MakePanelMeasurement(const PanelDetection& detection, const Pose3& X_BC,
                                      const Mat3& R_WB, double imu_orientation_var_rad2,
                                      double cov_scale);
/// Measurement predicted from the vehicle position and a landmark (p_WP_W, heading).
Vec4 PredictPanelMeasurement(const Vec3& p_WB_W, const Vec4& landmark, const Mat3& R_WB);
/// The landmark a measurement implies, given the vehicle position: the inverse of the above.
Vec4 LandmarkFromMeasurement(const Vec3& p_WB_W, const Vec4& z, const Mat3& R_WB);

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
  /// input a_WB_W (held over the interval; zero when unknown). Aborts if t_s < time_s().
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
  void CheckInitialized(const char* what) const;

  NavigationParams nav_;
  Pose3 X_BC_;
  double dvl_var_ = 0.0;
  double depth_var_ = 0.0;
  double imu_var_ = 0.0;
  double gate_detection_ = 0.0;
  double gate_dvl_ = 0.0;
  double gate_depth_ = 0.0;
  bool initialized_ = false;
  double t_s_ = 0.0;
  double last_d2_ = 0.0;
  StateVector x_;
  StateMatrix P_;
  std::array<int, kMaxLandmarks> landmark_offset_{};
  RejectionRun dvl_rejections_;
  RejectionRun depth_rejections_;
  RejectionRun detection_rejections_;
};

// ---- The valves: the panel landmark composed with the known offsets ---------------------------

/// A valve pose in W with the covariance of (p_WV_W [m], small rotation in W [rad]) errors.
struct ValveEstimate {
  Pose3 X_WV = Pose3::Identity();
  Mat6 cov = Mat6::Zero();
  double angle_rad = 0.0;       // handle angle used (from x_P about z_P)
  bool angle_measured = false;  // false: the scenario's initial angle (no measurement yet)
  // RMS over the three axes of the error of p_WV - p_WB, the valve relative to the vehicle
  // (what a reach from the vehicle depends on; Navigator::valve fills it from the filter's
  // cross-covariances), m. It grows while the panel is out of sight.
  double relative_position_std_m = 0.0;
};

/// X_WV = X_WP * X_PV(k, angle) with first-order covariance from the landmark's and the
/// angle's (variance angle_var_rad2). k must index panel.valves (std::out_of_range otherwise).
ValveEstimate ComposeValveEstimate(const LandmarkEstimate& panel_estimate, const PanelParams& panel,
                                   int k, double angle_rad, double angle_var_rad2);

/// Handle angle of each valve, filtered: a scalar Kalman filter per valve, from the scenario's
/// initial angle (variance initial_valve_angle_std_deg^2), a random walk of
/// valve_angle_drift_deg_s between measurements (a valve being turned is followed), measurements
/// of variance valve_angle_std_deg^2 unwrapped modulo pi (a T-bar is symmetric) next to the
/// estimate. A measurement whose innovation exceeds valve_angle_gate_sigma standard deviations is
/// an outlier (a jaw or a link taken for the bar, a stem edge) and is dropped; only
/// valve_angle_reset_after such measurements in a row, agreeing with one another, re-initialise
/// the estimate on the latest of them (the valve really is elsewhere).
class ValveAngleTracker {
 public:
  ValveAngleTracker(const PanelParams& panel, const NavigationParams& nav);
  /// Takes the measured angles of an accepted detection made at t_s (extra entries are
  /// ignored). Times must not decrease.
  void Update(double t_s, const PanelDetection& detection);
  int size() const { return static_cast<int>(angle_rad_.size()); }
  double angle_rad(int k) const { return at(angle_rad_, k); }
  /// Variance of angle_rad(k) as of the last update, rad^2.
  double variance_rad2(int k) const { return at(var_rad2_, k); }
  bool measured(int k) const { return at(measured_, k) != 0; }
  /// Measurements of valve k dropped as outliers so far.
  int rejected(int k) const { return at(rejected_total_, k); }

 private:
  template <class T>
  static T at(const std::vector<T>& v, int k) {
    return v.at(static_cast<std::size_t>(k));
  }

  std::vector<double> angle_rad_;
  std::vector<double> var_rad2_;
  std::vector<double> t_s_;  // of the last update, per valve
  std::vector<char> measured_;
  std::vector<int> rejected_in_row_;
  std::vector<double> last_rejected_rad_;
  std::vector<int> rejected_total_;
  double measured_var_ = 0.0;
  double drift_var_per_s_ = 0.0;
  double gate_sigma_ = 3.0;
  int reset_after_ = 5;
};

// ---- Detection events ------------------------------------------------------------------------

enum class DetectionTransition {
  kNone,            // nothing changed
  kFirstDetection,  // the landmark was just initialised
  kLost,            // lost_after_missed_ticks camera ticks in a row without an accepted detection
  kRegained,        // accepted again after being lost
};
const char* DetectionTransitionName(DetectionTransition transition);

/// Follows, camera tick by camera tick, whether the panel is being seen, for the loop's events.
class DetectionTracker {
 public:
  explicit DetectionTracker(int lost_after_missed_ticks);
  /// One camera tick: `accepted` = a detection arrived and the filter took it (or initialised).
  DetectionTransition OnCameraTick(bool accepted);
  bool in_view() const { return in_view_; }
  bool ever_seen() const { return ever_seen_; }
  int missed_ticks() const { return missed_; }

 private:
  int lost_after_;
  int missed_ = 0;
  bool in_view_ = false;
  bool ever_seen_ = false;
};

// ---- The navigation module: what the loop drives ----------------------------------------------

/// Estimates for logs (trajectory.csv): values and per-axis standard deviations.
struct NavigationEstimate {
  double t_s = 0.0;
  Vec3 p_WB_W = Vec3::Zero();
  Vec3 v_WB_W = Vec3::Zero();
  Vec3 p_WB_std_m = Vec3::Zero();
  Vec3 v_WB_std_m_s = Vec3::Zero();
  bool has_panel = false;
  Vec3 p_WP_W = Vec3::Zero();      // valid when has_panel
  double panel_heading_rad = 0.0;  // valid when has_panel
  Vec4 panel_std = Vec4::Zero();   // (m, m, m, rad), valid when has_panel
  bool panel_in_view = false;
};

struct SensorUpdateResult {
  UpdateResult dvl = UpdateResult::kSkipped;
  UpdateResult depth = UpdateResult::kSkipped;
};

struct CameraTickResult {
  UpdateResult update = UpdateResult::kSkipped;
  DetectionTransition transition = DetectionTransition::kNone;
};

/// EkfSlam + the latest IMU sample + valve angles + detection events, wired as the paper's
/// navigation module. Call order per physics step: OnSensors (every step; it acts only on
/// fresh samples), then OnCamera on camera ticks; read estimates at control ticks.
class Navigator {
 public:
  /// Uses scenario.navigation, .sensors, .camera (mount) and .panel (valve offsets, initial
  /// angles); copies what it needs, so the scenario need not outlive it.
  explicit Navigator(const Scenario& scenario);

  /// Starts the filter from the initial fix (Sensors::MakeInitialFix) with the covariance of
  /// navigation.initial_*_std.
  void Start(double t_s, const Vec3& p_WB_W, const Vec3& v_WB_W);
  /// Known acceleration used by later predictions (zero-order hold); default zero.
  void SetAccelerationInput(const Vec3& a_WB_W) { a_WB_W_ = a_WB_W; }
  /// Fresh samples of one step: keeps the IMU sample, predicts to each sample's time stamp and
  /// updates from depth and DVL (the DVL needs an IMU orientation first). Aborts before Start.
  SensorUpdateResult OnSensors(const SensorReadings& readings);
  /// One camera tick at t_s: predicts to t_s, updates from the detection (null when the panel
  /// was not detected), takes its handle angles if accepted, and reports the transition. The
  /// landmark is added once navigation.landmark_init_detections detections in a row agree, and
  /// re-initialised once navigation.landmark_reinit_after_rejections detections in a row were
  /// rejected by the filter while agreeing with one another (kReinitialized).
  CameraTickResult OnCamera(double t_s, const PanelDetection* detection);

  /// Valve k from the panel landmark (in view or not); empty before the first detection.
  /// Throws std::out_of_range for k outside panel.valves.
  std::optional<ValveEstimate> valve(int k) const;
  NavigationEstimate estimate() const;
  const EkfSlam& ekf() const { return ekf_; }
  /// Latest IMU sample (orientation used directly by the filter and the controllers).
  const std::optional<ImuSample>& imu() const { return imu_; }
  const ValveAngleTracker& valve_angles() const { return valve_angles_; }
  const DetectionTracker& detection_tracker() const { return tracker_; }

 private:
  // The panel update with the consensus rules: the landmark only from agreeing detections,
  // re-initialised from agreeing ones the filter keeps rejecting.
  UpdateResult UpdatePanel(const PanelDetection& detection, const Mat3& R_WB);

  PanelParams panel_;
  EkfSlam ekf_;
  ValveAngleTracker valve_angles_;
  DetectionTracker tracker_;
  LandmarkConsensus first_sightings_;
  LandmarkConsensus rejected_sightings_;
  bool reinitialize_ = true;
  std::optional<ImuSample> imu_;
  Vec3 a_WB_W_ = Vec3::Zero();
};

}  // namespace valvesim
