#pragma once
// The navigation module around the filter (docs/architecture.md, "Navigation"): valve estimates
// composed from the panel landmark, the per-valve handle-angle trackers, the detection tracker,
// and the Navigator that feeds the EkfSlam (core/ekf_slam.hpp) its sensors and detections.
#include <optional>
#include <vector>

#include "core/attitude_filter.hpp"
#include "core/commanded_acceleration.hpp"
#include "core/ekf_slam.hpp"

namespace valvesim {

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
  bool model_fault = false;  // this DVL sample ended the trust in model aiding (EkfSlam)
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
  /// Model-aided navigation (navigation.model_aided; core/commanded_acceleration.hpp): the
  /// commanded body force f_cmd_B_N, held over the dt_s the next predictions cover, sets their
  /// known acceleration until the next call. Call it every physics step, before OnSensors; without
  /// model aiding, or before Start and the first IMU sample, it does nothing. held: the vehicle
  /// is tied to something its model does not know (the jaws hold a valve): the filter's check
  /// of the model (EkfSlam::model_trusted) waits until it is free again.
  void OnCommand(double dt_s, const Vec3& f_cmd_B_N, bool held = false);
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
  /// Latest IMU sample, its orientation the attitude filter's (navigation.attitude_time_constant_s;
  /// the raw sample when 0): what the controllers use. The filter's own DVL and detection
  /// updates take the raw sample, whose white noise their covariances model.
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
  AttitudeFilter attitude_;
  std::optional<ImuSample> imu_;      // with the attitude filter's orientation
  std::optional<ImuSample> imu_raw_;  // as the IMU gave it, for the filter's updates
  Vec3 a_WB_W_ = Vec3::Zero();
  bool model_aided_ = false;
  CommandedAcceleration commanded_;
};

}  // namespace valvesim
