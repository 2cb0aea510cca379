#pragma once
// Dynamic movement primitive of Kormushev, Calinon and Caldwell (2011), extended by the paper
// (Sec. II) to six variables: the position and orientation of the end-effector E relative to
// the valve frame V. Learning is batch least squares over all demonstrations; reproduction is
// a stateful generator for the closed loop (DmpReproducer) or a batch Rollout. docs/dmp.md
// explains the choices below and how to read a learning report (core/dmp_report.hpp).
//
// Model (K Gaussians, phase time tau, learning coordinates z = [p_VE_V_m; o]):
//   o                  rpy_VE_rad ("rpy"), or ("quaternion") the rotation vector r of
//                      R_VE R_goal^T, continuous along the movement (|r| may exceed pi)
//   canonical system   s' = -alpha s, s(0) = 1, tau = -ln(s) / alpha (phase time, s)
//   basis              g_i(tau) = N(tau; c_i, sigma^2) / sum_j N(tau; c_j, sigma^2),
//                      c_i = i dc, dc = T/(K-1), sigma = basis_width dc; T = mean duration
//   end blend          h(tau) = (1 - b) g(tau) + b e_last, b = MinJerk((tau - T + dc) / dc)
//                      clamped to [0, 1]: over the last spacing the weight moves smoothly onto
//                      the last attractor (centre T); from T on it is the only one
//   acceleration       zdd = sum_i h_i(tau) [K_i^P (mu_i - z) - kv zd]              (paper Eq. 1)
// (i = 0 .. K-1.) So for tau >= T the reproduction is the damped spring
// zdd = K_last^P (mu_last - z) - kv zd, with mu_last the goal (pin_goal): it converges to the
// goal with the end stiffness, whatever the other attractors. The width scales with the spacing, so
// the basis' conditioning does not depend on T (condition number ~8 at the default 0.7, ~1e12
// at 2.7).
//
// Learning (LearnDmp), in order:
//  1. Each demonstration is unwrapped (UnwrapDemonstration), shifted by whole turns so that it
//     starts within pi of the first one, and resampled by linear interpolation to
//     num_samples points over its own duration. Every demonstration is then time-normalised
//     to the common duration T = mean duration: sample k sits at tau_k = k T / (N - 1).
//     Quaternion mode: R_goal is the mean (Karcher) of the end orientations; each sample's
//     rotation vector r relative to it is taken continuous along the demonstration, starting
//     from the principal value at its end.
//  2. Velocities and accelerations by central differences (one-sided at the ends) on that
//     grid, each preceded by a centred moving average of smoothing_points samples (the window
//     shrinks symmetrically at the ends, so the end points are kept).
//  3. Attractors: least squares  sum_i h_i(tau_k) mu_i = y_k  over every sample of every
//     demonstration, with y = z + zd kv/kp + zdd/kp (the trajectory with scalar stiffness kp),
//     plus ridge * (mean diagonal of H^T H) * |mu_i - y(c_i)|^2: a pull toward the target at
//     the centre, scaled to the data, that keeps attractors of a badly conditioned basis
//     near the movement. pin_goal fixes mu_last at the mean end pose instead of fitting it.
//  4. Stiffness "learned": per attractor, the h_i-weighted covariance S_i of the residuals
//     y - mu_i over all samples; W_i = (S_i + regularization I)^-1; the eigenvalues of all W_i
//     together are mapped linearly from [min, max] onto [kp_floor, kp_max] (all equal: kp,
//     clamped into the range), kp_floor = max(kp_min, 20 / T^2) (capped at kp_max): the
//     softest spring's period at most 1.4 T, so movements shorter than ~2 s are followed;
//     K_i^P = V_i diag(mapped) V_i^T. "scalar": K_i^P = kp I.
//  5. refit_attractors (learned stiffness only): the attractors are re-solved for the learned
//     stiffness, i.e. least squares of  sum_i h_i K_i^P mu_i = zdd + kv zd + (sum_i h_i K_i^P) z
//     (same ridge), so that the mean demonstration is (nearly) a solution of the reproduction
//     dynamics. Without it (the authors' code) a lower learned stiffness makes the
//     reproduction lag.
//
// Determinism: no clocks, no randomness; the same inputs give bit-identical models and
// reproductions.
#include <string>
#include <vector>

#include "core/demonstration.hpp"
#include "core/dmp_model.hpp"
#include "core/frames.hpp"

namespace valvesim {

using Mat6 = Eigen::Matrix<double, 6, 6>;

/// A learned DMP. Poses are x = [p_VE_V_m (m); rpy_VE_rad (rad)], as in Demonstration.
struct DmpModel {
  DmpParams params;               // the parameters it was learned with
  double duration_s = 0.0;        // T: common (mean) demonstration duration, s
  double variance_s2 = 0.0;       // sigma^2 = (basis_width T/(K-1))^2, s^2
  double kv = 0.0;                // resolved damping (kv_mode applied), 1/s
  std::vector<double> centers_s;  // K Gaussian centres c_i = i T/(K-1), s
  std::vector<Vec6> attractors;   // K attractors mu_i in learning coordinates (file comment)
  std::vector<Mat6> stiffness;    // K symmetric positive definite K_i^P, 1/s^2
  Vec6 start = Vec6::Zero();      // mean start pose of the demonstrations
  Vec6 goal = Vec6::Zero();       // mean end pose; quaternion mode: its rpy is R_goal
  // Demonstration metadata.
  std::vector<double> demo_durations_s;   // one per demonstration, s
  std::vector<std::string> demo_sources;  // Demonstration::source, one per demonstration
  std::string demo_origin;                // "files", "pilot", ... (set by the caller; "" unknown)
  std::vector<Vec6> mean_pose;            // mean demonstration pose at tau_k = k T/(N-1), k < N

  int num_basis() const { return static_cast<int>(centers_s.size()); }
};

/// A violated constraint on DmpParams: the field and a Ceres-style message
/// ("`dmp.num_basis >= 2`, got 0").
struct DmpParamIssue {
  std::string field;  // e.g. "num_basis"
  std::string message;
};

/// Every violated constraint of `p` (ranges, options, cross-field). Never throws.
std::vector<DmpParamIssue> DmpParamIssues(const DmpParams& p);

/// Learns a model from `demos` (see the file comment). Throws std::invalid_argument when the
/// parameters are invalid (all DmpParamIssues, one per line), when `demos` is empty, or when a
/// demonstration is malformed (DemonstrationProblem, naming its index and source). It does
/// not judge the result: DmpReportProblem (core/dmp_report.hpp) does.
DmpModel LearnDmp(const std::vector<Demonstration>& demos, const DmpParams& params);

/// Checks that a model (e.g. one just loaded) is usable and consistent: parameters valid,
/// K >= 2 with matching sizes, centres, variance and kv as the parameters define them,
/// positive duration equal to the mean demonstration duration, finite values, symmetric
/// positive definite stiffness within the parameters' range, num_samples mean poses.
/// Returns a description of the first problem, or "". With `field`, also the model file's
/// key the problem concerns, as a JSON pointer without the leading "/" ("stiffness/3").
std::string DmpModelProblem(const DmpModel& model, std::string* field = nullptr);

/// The weights h_i(tau_s) (basis and end blend, see the file comment) into h[0..K); they sum
/// to 1. Basis weights below 1e-12 of the largest are exactly 0. No allocation.
void DmpBasisWeights(const DmpModel& model, double tau_s, double* h);

/// One reproduction step's output. Poses and velocities of E relative to V, in V.
struct DmpStep {
  Vec6 x = Vec6::Zero();             // desired pose: p_VE_V_m (m), rpy_VE_rad (rad, continuous)
  Vec6 xd = Vec6::Zero();            // its time derivative: m/s and rpy rates, rad/s (rates
                                     // are 0 at pitch +-pi/2, where they are undefined)
  Vec3 w_VE_V_rad_s = Vec3::Zero();  // desired angular velocity of E relative to V, in V
  double t_s = 0.0;                  // time since Reset, s
  double tau_s = 0.0;                // phase time (= t_s with phase "time"), s
  double s = 1.0;                    // phase s = exp(-alpha tau)
  double tracking_error_m = 0.0;     // e of the last phase-stopping update (0 without x_actual)
  bool finished = false;             // tau_s >= T: the movement has played out; stepping on
                                     // converges to the goal attractor
};

/// The closed-loop generator. Owns a copy of the model; Reset and Step never allocate.
class DmpReproducer {
 public:
  /// Precondition: DmpModelProblem(model) is "" (LearnDmp and LoadDmpModel guarantee it);
  /// throws std::invalid_argument otherwise.
  explicit DmpReproducer(const DmpModel& model);

  /// Starts a reproduction at pose x0 (p_VE_V_m, rpy_VE_rad) with velocity xd0 (m/s, rpy
  /// rates), at phase time tau0_s (clamped to [0, T]; 0: phase s = 1, the whole movement).
  /// The orientation of x0 is taken in the representative nearest the model's start: rpy
  /// moved by whole turns, or the rotation vector relative to R_goal.
  void Reset(const Vec6& x0, const Vec6& xd0 = Vec6::Zero(), double tau0_s = 0.0);

  /// Advances by dt_s > 0 (in substeps <= params.max_substep_s; semi-implicit Euler).
  /// x_actual: the measured pose of E in V, or null. With phase "stopping" and a non-null
  /// x_actual, the phase advances at the rate 1 / (1 + alpha_e e^2), where
  /// e^2 = |p_actual - p_desired|^2 + (w theta)^2 (m^2), theta the angle between the actual and
  /// desired orientations, and p_desired the pose before this step; otherwise at rate 1.
  const DmpStep& Step(double dt_s, const Vec6* x_actual);

  /// Replaces the generator's pose and velocity (phase unchanged), e.g. to inject a
  /// perturbation or to re-synchronise with the measured pose. The orientation is taken in
  /// the representative nearest the current one.
  void SetState(const Vec6& x, const Vec6& xd);

  /// Acceleration of Eq. 1 at phase time tau_s for the current state, in learning
  /// coordinates (orientation part: rpy accelerations, or the second derivative of the
  /// rotation vector relative to R_goal). No allocation.
  Vec6 Acceleration(double tau_s) const;

  const DmpStep& state() const { return out_; }
  const DmpModel& model() const { return model_; }

 private:
  Vec6 ToCoordinates(const Vec6& x, const Vec6& reference) const;
  void Substep(double h_s);
  void UpdateOutput();

  DmpModel model_;
  bool quaternion_ = false;
  bool stopping_ = false;
  Mat3 R_goal_ = Mat3::Identity();  // quaternion mode: the chart's origin
  Vec6 z_start_ = Vec6::Zero();     // the model's start in learning coordinates
  mutable std::vector<double> h_;   // weights scratch, size K
  Vec6 z_ = Vec6::Zero();           // state in learning coordinates
  Vec6 zd_ = Vec6::Zero();          // its derivative
  DmpStep out_;
};

/// A batch reproduction sampled every dt_s from t = 0 to duration_s (both included).
struct DmpRollout {
  std::vector<double> t_s;
  std::vector<double> tau_s;
  std::vector<double> s;
  std::vector<Vec6> x;   // desired pose (p_VE_V_m, rpy_VE_rad)
  std::vector<Vec6> xd;  // its derivative
};

/// Reproduces the model from x0 at rest with plain time. Throws std::invalid_argument if
/// dt_s <= 0 or duration_s < 0.
DmpRollout Rollout(const DmpModel& model, const Vec6& x0, double dt_s, double duration_s);

/// RMS distance, m, between the positions p_VE_V_m[k] and the demonstrations' mean position
/// at the same phase time tau_s[k] (linear interpolation in model.mean_pose; phase times past
/// T compare with the mean end position). Aligning by phase rather than clock time means a
/// reproduction slowed by phase stopping is not counted as lagging. Throws
/// std::invalid_argument if the vectors are empty or differ in size.
double RmsToDemoMean(const DmpModel& model, const std::vector<double>& tau_s,
                     const std::vector<Vec3>& p_VE_V_m);
/// Same, for a rollout's positions.
double RmsToDemoMean(const DmpModel& model, const DmpRollout& rollout);

/// The mean demonstration pose at phase time tau_s (clamped to [0, T]), linear
/// interpolation in model.mean_pose.
Vec6 MeanPoseAt(const DmpModel& model, double tau_s);

/// The phase time from which the rest of the learned movement is a re-approach from
/// distance_m: the last tau_k = k T/(N-1) at which the demonstrations' mean position was at
/// least distance_m from the goal position (0 if it never was; T if distance_m <= 0).
double PhaseAtDistance(const DmpModel& model, double distance_m);

}  // namespace valvesim
