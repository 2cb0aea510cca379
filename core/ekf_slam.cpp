#include "core/ekf_slam.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace valvesim {
namespace {

// The assumed sensor variances never go below this, so a noiseless sensor in a scenario does
// not make the innovation covariance singular.
constexpr double kMinVariance = 1e-12;

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "valvesim: navigation invariant violated: %s\n", what);
  std::abort();
}

double Square(double v) { return v * v; }

}  // namespace

const char* UpdateResultName(UpdateResult result) {
  switch (result) {
    case UpdateResult::kAccepted:
      return "accepted";
    case UpdateResult::kRejected:
      return "rejected";
    case UpdateResult::kInitialized:
      return "initialized";
    case UpdateResult::kSkipped:
      return "skipped";
    case UpdateResult::kReacquired:
      return "reacquired";
    case UpdateResult::kPending:
      return "pending";
    case UpdateResult::kReinitialized:
      return "reinitialized";
  }
  return "?";
}

// ---- EkfSlam ---------------------------------------------------------------------------------

EkfSlam::EkfSlam(const NavigationParams& nav, const SensorParams& sensors, const Pose3& X_BC)
    : nav_(nav), X_BC_(X_BC) {
  dvl_var_ = std::max(Square(sensors.dvl.velocity_noise_m_s), kMinVariance);
  depth_var_ = std::max(Square(sensors.depth.noise_m), kMinVariance);
  imu_var_ =
      nav.model_imu_orientation_noise ? Square(DegToRad(sensors.imu.orientation_noise_deg)) : 0.0;
  disturbance_ = nav.model_aided;
  gate_detection_ = ChiSquareQuantile(nav.detection_gate_probability, kLandmarkStateDim);
  gate_dvl_ = ChiSquareQuantile(nav.dvl_gate_probability, 3);
  gate_maneuver_ = ChiSquareQuantile(nav.maneuver_gate_probability, 3);
  gate_depth_ = ChiSquareQuantile(nav.depth_gate_probability, 1);
  if (disturbance_ && nav.model_check_window > 0) {
    gate_model_ = ChiSquareQuantile(nav.model_check_probability, 3 * nav.model_check_window);
    model_d2_.assign(static_cast<std::size_t>(nav.model_check_window), 0.0);
  }
  landmark_offset_.fill(-1);
}

void EkfSlam::CheckInitialized(const char* what) const {
  if (!initialized_) Fail(what);
}

void EkfSlam::Initialize(double t_s, const Vec3& p_WB_W, const Vec3& v_WB_W, const Mat6& cov) {
  t_s_ = t_s;
  last_dvl_t_s_ = t_s;
  const int n = vehicle_state_dim();
  x_.setZero(n);
  x_.segment<3>(0) = p_WB_W;
  x_.segment<3>(3) = v_WB_W;
  P_.setZero(n, n);
  P_.topLeftCorner<kVehicleStateDim, kVehicleStateDim>() = cov;
  if (disturbance_) {
    P_.block<3, 3>(6, 6) = Square(nav_.initial_disturbance_std_m_s2) * Mat3::Identity();
  }
  landmark_offset_.fill(-1);
  last_d2_ = 0.0;
  model_trusted_ = true;
  model_d2_count_ = 0;
  model_check_paused_ = false;
  model_fault_.reset();
  dvl_rejections_ = depth_rejections_ = detection_rejections_ = RejectionRun{};
  initialized_ = true;
}

void EkfSlam::Initialize(double t_s, const Vec3& p_WB_W, const Vec3& v_WB_W) {
  Vec6 var;
  var << Vec3::Constant(Square(nav_.initial_position_std_m)),
      Vec3::Constant(Square(nav_.initial_velocity_std_m_s));
  Initialize(t_s, p_WB_W, v_WB_W, Mat6(var.asDiagonal()));
}

void EkfSlam::Predict(double t_s, const Vec3& a_WB_W) {
  CheckInitialized("EkfSlam::Predict before Initialize");
  const double dt = t_s - t_s_;
  if (!(dt >= 0.0)) Fail("EkfSlam::Predict: time went backwards");
  if (dt == 0.0) return;
  if (model_trusted()) {
    PredictWithDisturbance(dt, a_WB_W);
    t_s_ = t_s;
    return;
  }
  // Without model aiding, or after the model lost the filter's trust (its input ignored).
  const Vec3 a = disturbance_ ? Vec3::Zero() : a_WB_W;
  x_.segment<3>(0) += dt * x_.segment<3>(3) + 0.5 * dt * dt * a;
  x_.segment<3>(3) += dt * a;
  // P <- F P F^T + Q with F = [I, dt I; 0, I] on the vehicle block, landmarks static: first the
  // rows (F P), then the columns ((F P) F^T). Disjoint blocks: no aliasing, no temporaries.
  P_.topRows<3>() += dt * P_.middleRows<3>(3);
  P_.leftCols<3>() += dt * P_.middleCols<3>(3);
  const double q = nav_.accel_psd_m2_s3;
  const Mat3 I = Mat3::Identity();
  P_.block<3, 3>(0, 0) += (q * dt * dt * dt / 3.0) * I;
  P_.block<3, 3>(0, 3) += (q * dt * dt / 2.0) * I;
  P_.block<3, 3>(3, 0) += (q * dt * dt / 2.0) * I;
  P_.block<3, 3>(3, 3) += (q * dt) * I;
  t_s_ = t_s;
}

void EkfSlam::PredictWithDisturbance(double dt, const Vec3& a_WB_W) {
  const Vec3 a = a_WB_W + x_.segment<3>(6);  // d is held over the interval
  x_.segment<3>(0) += dt * x_.segment<3>(3) + 0.5 * dt * dt * a;
  x_.segment<3>(3) += dt * a;
  // F P F^T, rows then columns as in Predict (each block row reads only rows below it).
  const double h = 0.5 * dt * dt;
  P_.topRows<3>() += dt * P_.middleRows<3>(3) + h * P_.middleRows<3>(6);
  P_.middleRows<3>(3) += dt * P_.middleRows<3>(6);
  P_.leftCols<3>() += dt * P_.middleCols<3>(3) + h * P_.middleCols<3>(6);
  P_.middleCols<3>(3) += dt * P_.middleCols<3>(6);
  // Q: white acceleration (psd q) on v, and the random walk of d (psd qd) integrated twice.
  const double q = nav_.process_accel_psd_m2_s3();
  const double qd = nav_.disturbance_psd_m2_s5;
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  const Mat3 I = Mat3::Identity();
  P_.block<3, 3>(0, 0) += (q * dt3 / 3.0 + qd * dt3 * dt2 / 20.0) * I;
  P_.block<3, 3>(0, 3) += (q * dt2 / 2.0 + qd * dt2 * dt2 / 8.0) * I;
  P_.block<3, 3>(3, 0) += (q * dt2 / 2.0 + qd * dt2 * dt2 / 8.0) * I;
  P_.block<3, 3>(3, 3) += (q * dt + qd * dt3 / 3.0) * I;
  P_.block<3, 3>(0, 6) += (qd * dt3 / 6.0) * I;
  P_.block<3, 3>(6, 0) += (qd * dt3 / 6.0) * I;
  P_.block<3, 3>(3, 6) += (qd * dt2 / 2.0) * I;
  P_.block<3, 3>(6, 3) += (qd * dt2 / 2.0) * I;
  P_.block<3, 3>(6, 6) += (qd * dt) * I;
}

template <int M>
UpdateResult EkfSlam::Update(
    const Eigen::Matrix<double, M, 1>& y,
    const Eigen::Matrix<double, M, Eigen::Dynamic, Eigen::RowMajor, M, kMaxStateDim>& H,
    const Eigen::Matrix<double, M, M>& R, double gate) {
  using MatNM = Eigen::Matrix<double, Eigen::Dynamic, M, Eigen::ColMajor, kMaxStateDim, M>;
  const int n = state_dim();
  MatNM PHt;
  PHt.noalias() = P_ * H.transpose();
  Eigen::Matrix<double, M, M> S;
  S.noalias() = H * PHt;
  S += R;
  const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(S);
  if (llt.info() != Eigen::Success) {
    last_d2_ = std::numeric_limits<double>::infinity();
    return UpdateResult::kRejected;
  }
  last_d2_ = y.dot(llt.solve(y));
  if (!(last_d2_ <= gate)) return UpdateResult::kRejected;
  // K = P H^T S^-1; S is symmetric, so K^T = S^-1 (P H^T)^T.
  const MatNM K = llt.solve(PHt.transpose()).transpose();
  x_.noalias() += K * y;
  // Joseph form: P = (I - K H) P (I - K H)^T + K R K^T, then re-symmetrised.
  StateMatrix IKH = StateMatrix::Identity(n, n);
  IKH.noalias() -= K * H;
  StateMatrix IKHP;
  IKHP.noalias() = IKH * P_;
  const MatNM KR = K * R;
  P_.noalias() = IKHP * IKH.transpose();
  P_.noalias() += KR * K.transpose();
  IKHP = 0.5 * (P_ + P_.transpose());
  P_ = IKHP;
  return UpdateResult::kAccepted;
}

UpdateResult EkfSlam::UpdateDvl(const Vec3& v_WB_B, const Mat3& R_WB) {
  CheckInitialized("EkfSlam::UpdateDvl before Initialize");
  const Vec3 v_W = x_.segment<3>(3);
  const Vec3 y = v_WB_B - R_WB.transpose() * v_W;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor, 3, kMaxStateDim> H(3, state_dim());
  H.setZero();
  H.block<3, 3>(0, 3) = R_WB.transpose();
  // The IMU rotation error dphi enters as R_WB^T [v_W]x dphi.
  const Mat3 Sv = R_WB.transpose() * Skew(v_W);
  const Mat3 R = dvl_var_ * Mat3::Identity() + imu_var_ * Sv * Sv.transpose();
  if (model_trusted()) AdaptToManeuver(y, R, R_WB);
  last_dvl_t_s_ = t_s_;
  const UpdateResult result = Update<3>(y, H, R, gate_dvl_);
  if (model_trusted() && !model_d2_.empty() && !model_check_paused_) CheckModel();
  if (result != UpdateResult::kRejected) {
    dvl_rejections_.count = 0;
    return result;
  }
  if (!ShouldReacquire(&dvl_rejections_, nav_.dvl_reacquire_after_rejections)) return result;
  const double tau = t_s_ - dvl_rejections_.first_t_s;
  // As if the velocity had jumped by the innovation (in W) when the rejections began:
  // P += J J^T with J = (tau u, u).
  const Vec3 u = R_WB * y;
  const Mat3 uu = u * u.transpose();
  P_.block<3, 3>(0, 0) += tau * tau * uu;
  P_.block<3, 3>(0, 3) += tau * uu;
  P_.block<3, 3>(3, 0) += tau * uu;
  P_.block<3, 3>(3, 3) += uu;
  return Update<3>(y, H, R, gate_dvl_) == UpdateResult::kAccepted ? UpdateResult::kReacquired
                                                                  : UpdateResult::kRejected;
}

void EkfSlam::PauseModelCheck(bool paused) {
  if (model_check_paused_ && !paused) model_d2_count_ = 0;
  model_check_paused_ = paused;
}

void EkfSlam::CheckModel() {
  const int window = static_cast<int>(model_d2_.size());
  // A failed factorisation is an infinite distance: the window's sum then crosses the gate.
  model_d2_[static_cast<std::size_t>(model_d2_count_ % window)] = last_d2_;
  ++model_d2_count_;
  if (model_d2_count_ < window) return;
  double sum = 0.0;  // summed afresh each sample: no running sum's rounding to carry along
  for (const double d2 : model_d2_) sum += d2;
  if (!(sum > gate_model_)) return;
  model_trusted_ = false;
  model_fault_ = ModelCheck{t_s_, sum, gate_model_, window};
  // d_WB_W is known to be zero from now on: neither the prediction nor an update moves it.
  x_.segment<3>(6).setZero();
  P_.middleRows<3>(6).setZero();
  P_.middleCols<3>(6).setZero();
}

void EkfSlam::AdaptToManeuver(const Vec3& y, const Mat3& R, const Mat3& R_WB) {
  const Mat3 R_BW = R_WB.transpose();
  const Mat3 S = R_BW * P_.block<3, 3>(3, 3) * R_WB + R;
  const Eigen::LLT<Mat3> llt(S);
  if (llt.info() != Eigen::Success || y.dot(llt.solve(y)) <= gate_maneuver_) return;
  // A load the model does not know has acted since the last DVL sample. Either a blow, over
  // by now (the velocity jumped by u at about mid-interval: J_v = (T/2 u, u, 0)), or one that
  // goes on (a push, a current setting in: an acceleration a = u / T all along T, that the
  // disturbance takes up at once rather than lag it with model aiding's small process noise:
  // J_a = (T^2/2 a, T a, a)). P += J_v J_v^T + J_a J_a^T on (p, v, d): this sample's update
  // splits u between the two, and the next ones, on which the two part, tell which it was. (With
  // J_a alone, d would take all of a blow, certain of it, and the next sample would find the
  // velocity running off the other way.)
  const double T = std::max(t_s_ - last_dvl_t_s_, 1e-3);
  const Vec3 u = R_WB * y;
  const Vec3 a = u / T;
  Eigen::Matrix<double, 9, 1> J_v, J_a;
  J_v << 0.5 * T * u, u, Vec3::Zero();
  J_a << 0.5 * T * T * a, T * a, a;
  P_.topLeftCorner<9, 9>() += J_v * J_v.transpose() + J_a * J_a.transpose();
}

bool EkfSlam::ShouldReacquire(RejectionRun* run, int reacquire_after) {
  if (run->count == 0) run->first_t_s = t_s_;
  ++run->count;
  if (reacquire_after <= 0 || run->count <= reacquire_after) return false;
  run->count = 0;
  return true;
}

UpdateResult EkfSlam::UpdateDepth(double z_W_m) {
  CheckInitialized("EkfSlam::UpdateDepth before Initialize");
  Eigen::Matrix<double, 1, 1> y(z_W_m - x_(2));
  Eigen::Matrix<double, 1, Eigen::Dynamic, Eigen::RowMajor, 1, kMaxStateDim> H(1, state_dim());
  H.setZero();
  H(0, 2) = 1.0;
  const Eigen::Matrix<double, 1, 1> R(depth_var_);
  const UpdateResult result = Update<1>(y, H, R, gate_depth_);
  if (result != UpdateResult::kRejected) {
    depth_rejections_.count = 0;
    return result;
  }
  if (!ShouldReacquire(&depth_rejections_, nav_.depth_reacquire_after_rejections)) return result;
  P_(2, 2) += y(0) * y(0);
  return Update<1>(y, H, R, gate_depth_) == UpdateResult::kAccepted ? UpdateResult::kReacquired
                                                                    : UpdateResult::kRejected;
}

UpdateResult EkfSlam::UpdatePanel(const PanelDetection& detection, const Mat3& R_WB,
                                  int landmark_id) {
  CheckInitialized("EkfSlam::UpdatePanel before Initialize");
  if (landmark_id < 0 || landmark_id >= kMaxLandmarks) Fail("UpdatePanel: bad landmark id");
  const PanelMeasurement m = Measure(detection, R_WB);
  const int offset = landmark_offset_[static_cast<std::size_t>(landmark_id)];
  if (offset < 0) return AddLandmark(m, R_WB, landmark_id);

  const Vec4 landmark = x_.segment<4>(offset);
  Vec4 y = m.z - PredictPanelMeasurement(x_.segment<3>(0), landmark, R_WB);
  y(3) = WrapAngle(y(3));
  Eigen::Matrix<double, 4, Eigen::Dynamic, Eigen::RowMajor, 4, kMaxStateDim> H(4, state_dim());
  H.setZero();
  H.block<3, 3>(0, 0) = -R_WB.transpose();
  H.block<3, 3>(0, offset) = R_WB.transpose();
  H(3, offset + 3) = 1.0;
  UpdateResult result = Update<4>(y, H, m.R, gate_detection_);
  if (result != UpdateResult::kRejected) {
    detection_rejections_.count = 0;
  } else if (ShouldReacquire(&detection_rejections_, nav_.detection_reacquire_after_rejections)) {
    // The panel is static: a persistent disagreement means the vehicle moved unseen (its
    // position takes the discrepancy) or the landmark heading is off (it takes the rest).
    const Vec3 u = R_WB * y.head<3>();
    P_.block<3, 3>(0, 0) += u * u.transpose();
    P_(offset + 3, offset + 3) += y(3) * y(3);
    result = Update<4>(y, H, m.R, gate_detection_) == UpdateResult::kAccepted
                 ? UpdateResult::kReacquired
                 : UpdateResult::kRejected;
  }
  x_(offset + 3) = WrapAngle(x_(offset + 3));
  return result;
}

PanelMeasurement EkfSlam::Measure(const PanelDetection& detection, const Mat3& R_WB) const {
  PanelMeasurement m =
      MakePanelMeasurement(detection, X_BC_, R_WB, imu_var_, nav_.detection_cov_scale);
  m.R.diagonal().array() += kMinVariance;  // a noiseless detection must not make P singular
  return m;
}

LandmarkCandidate EkfSlam::PanelCandidate(const PanelDetection& detection, const Mat3& R_WB) const {
  const PanelMeasurement m = Measure(detection, R_WB);
  Mat4 Gz = Mat4::Identity();
  Gz.topLeftCorner<3, 3>() = R_WB;
  return {LandmarkFromMeasurement(x_.segment<3>(0), m.z, R_WB), Gz * m.R * Gz.transpose()};
}

void EkfSlam::SetLandmarkFromMeasurement(const PanelMeasurement& m, const Mat3& R_WB, int n) {
  // landmark = g(p_WB, z) = (p_WB + R_WB z_p, z_h): Gx = d g / d x (only p_WB), Gz = d g / d z.
  // Its correlations are with the vehicle only (any other landmark's follow through it).
  const int dim = state_dim();
  Eigen::Matrix<double, 4, Eigen::Dynamic, Eigen::RowMajor, 4, kMaxStateDim> Gx(4, dim);
  Gx.setZero();
  Gx.block<3, 3>(0, 0) = Mat3::Identity();
  Mat4 Gz = Mat4::Identity();
  Gz.topLeftCorner<3, 3>() = R_WB;
  P_.block(n, 0, kLandmarkStateDim, dim).setZero();
  P_.block(0, n, dim, kLandmarkStateDim).setZero();
  const Eigen::Matrix<double, 4, Eigen::Dynamic, Eigen::RowMajor, 4, kMaxStateDim> GxP = Gx * P_;
  const Mat4 P_LL = GxP.leftCols<kVehicleStateDim>() * Gx.leftCols<kVehicleStateDim>().transpose() +
                    Gz * m.R * Gz.transpose();
  x_.segment<4>(n) = LandmarkFromMeasurement(x_.segment<3>(0), m.z, R_WB);
  P_.block(n, 0, kLandmarkStateDim, dim) = GxP;
  P_.block(0, n, dim, kLandmarkStateDim) = GxP.transpose();
  P_.block<4, 4>(n, n) = 0.5 * (P_LL + P_LL.transpose());
  last_d2_ = 0.0;
}

UpdateResult EkfSlam::AddLandmark(const PanelMeasurement& m, const Mat3& R_WB, int id) {
  const int n = state_dim();
  if (n + kLandmarkStateDim > kMaxStateDim) Fail("AddLandmark: state full");
  x_.conservativeResize(n + kLandmarkStateDim);
  P_.conservativeResize(n + kLandmarkStateDim, n + kLandmarkStateDim);
  x_.segment<4>(n).setZero();
  SetLandmarkFromMeasurement(m, R_WB, n);
  landmark_offset_[static_cast<std::size_t>(id)] = n;
  return UpdateResult::kInitialized;
}

UpdateResult EkfSlam::ReinitializeLandmark(const PanelDetection& detection, const Mat3& R_WB,
                                           int id) {
  CheckInitialized("EkfSlam::ReinitializeLandmark before Initialize");
  const int offset = landmark_offset(id);
  if (offset < 0) Fail("ReinitializeLandmark: no such landmark");
  SetLandmarkFromMeasurement(Measure(detection, R_WB), R_WB, offset);
  detection_rejections_ = RejectionRun{};
  return UpdateResult::kReinitialized;
}

int EkfSlam::landmark_offset(int id) const {
  if (id < 0 || id >= kMaxLandmarks) return -1;
  return landmark_offset_[static_cast<std::size_t>(id)];
}

bool EkfSlam::has_landmark(int id) const { return landmark_offset(id) >= 0; }

std::optional<LandmarkEstimate> EkfSlam::landmark(int id) const {
  const int offset = landmark_offset(id);
  if (offset < 0) return std::nullopt;
  LandmarkEstimate e;
  e.p_WP_W = x_.segment<3>(offset);
  e.heading_rad = x_(offset + 3);
  e.cov = P_.block<4, 4>(offset, offset);
  return e;
}

double EkfSlam::NeesPosition(const Vec3& p_true) const {
  return Nees<3>(Vec3(p_true - p_WB_W()), cov_p_WB());
}

double EkfSlam::NeesLandmark(int id, const Vec3& p_WP_true, double heading_true) const {
  const std::optional<LandmarkEstimate> l = landmark(id);
  if (!l) Fail("NeesLandmark: no such landmark");
  Vec4 e;
  e << p_WP_true - l->p_WP_W, WrapAngle(heading_true - l->heading_rad);
  return Nees<4>(e, l->cov);
}

}  // namespace valvesim
