// The filter math alone: chi-square helpers, prediction, each update against a reference Kalman
// update with finite-difference Jacobians, landmark augmentation, the noise maps against Monte
// Carlo, Joseph-form safety, gating, the valve composition and the event helpers.
#include "core/ekf_slam.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>

#include "core/rng.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

Vec3 RandomVec3(Rng& rng, double s) {
  const double x = rng.Normal(0.0, s), y = rng.Normal(0.0, s), z = rng.Normal(0.0, s);
  return Vec3(x, y, z);
}

Mat3 Exp(const Vec3& v) {
  const double a = v.norm();
  return a == 0.0 ? Mat3::Identity() : Mat3(Eigen::AngleAxisd(a, v / a).toRotationMatrix());
}

// Central finite-difference Jacobian of f: R^n -> R^m at x.
MatX NumericJacobian(const std::function<VecX(const VecX&)>& f, const VecX& x, double h = 1e-6) {
  const VecX f0 = f(x);
  MatX J(f0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    VecX xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

// Reference (textbook) Kalman update x+ = x + K y, P+ = (I - K H) P.
void ReferenceUpdate(const VecX& y, const MatX& H, const MatX& R, VecX* x, MatX* P) {
  const MatX S = H * *P * H.transpose() + R;
  const MatX K = *P * H.transpose() * S.inverse();
  *x += K * y;
  *P = (MatX::Identity(x->size(), x->size()) - K * H) * *P;
}

struct Fixture {
  NavigationParams nav;
  SensorParams sensors;
  Pose3 X_BC = CameraParams{}.X_BC();
  Mat3 R_WB = RotationFromRpy(0.05, -0.03, 0.4);
  Vec3 p_WB = Vec3(0.2, -0.1, 5.0);
  Vec3 v_WB = Vec3(0.1, 0.05, -0.02);
  Vec3 p_WP = Vec3(1.6, 0.5, 5.5);
  double heading = 0.35;

  PanelDetection TrueDetection() const {
    const Pose3 X_WC = MakePose(R_WB, p_WB) * X_BC;
    PanelDetection d;
    d.X_CP = X_WC.inverse() * MakePose(PanelRotation(heading), p_WP);
    Vec6 var;
    var << 1e-4, 1e-4, 2e-4, 3e-4, 3e-4, 3e-4;
    d.cov_CP = var.asDiagonal();
    return d;
  }
  // A filter with the panel initialised, after a few updates (so P has full cross terms).
  EkfSlam Started() const {
    EkfSlam ekf(nav, sensors, X_BC);
    ekf.Initialize(0.0, p_WB, v_WB);
    EXPECT_EQ(ekf.UpdatePanel(TrueDetection(), R_WB), UpdateResult::kInitialized);
    ekf.Predict(0.1);
    ekf.UpdateDvl(R_WB.transpose() * v_WB, R_WB);
    ekf.Predict(0.2);
    return ekf;
  }
};

TEST(ChiSquare, MatchesClosedFormsAndTables) {
  for (double x : {0.1, 1.0, 3.0, 10.0}) {
    EXPECT_NEAR(ChiSquareCdf(x, 2), 1.0 - std::exp(-x / 2.0), 1e-12);
    EXPECT_NEAR(ChiSquareCdf(x, 1), std::erf(std::sqrt(x / 2.0)), 1e-12);
  }
  EXPECT_NEAR(ChiSquareQuantile(0.95, 1), 3.841459, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 3), 7.814728, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 4), 9.487729, 1e-5);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 4), 18.46683, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.999, 3), 16.26624, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.5, 2), 2.0 * std::log(2.0), 1e-9);
  // Large dof: Wilson-Hilferty is accurate to a few 1e-4 relative.
  for (double p : {0.025, 0.975}) {
    const int k = 150;
    const double zq = p < 0.5 ? -1.959964 : 1.959964;
    const double wh = k * std::pow(1.0 - 2.0 / (9.0 * k) + zq * std::sqrt(2.0 / (9.0 * k)), 3);
    EXPECT_NEAR(ChiSquareQuantile(p, k), wh, 1e-3 * wh);
  }
}

TEST(PanelGeometry, RotationMatchesPanelParamsAndHeadingInverts) {
  for (double deg : {0.0, 30.0, -120.0, 179.0}) {
    PanelParams p;
    p.heading_deg = deg;
    EXPECT_TRUE(PanelRotation(DegToRad(deg)).isApprox(p.R_WP(), 1e-12)) << deg;
    EXPECT_NEAR(PanelHeading(p.R_WP()), DegToRad(deg), 1e-12);
  }
}

TEST(EkfSlam, PredictMatchesTheConstantVelocityModel) {
  Fixture f;
  EkfSlam ekf = f.Started();
  const VecX x0 = ekf.state();
  const MatX P0 = ekf.covariance();
  const double dt = 0.37;
  const Vec3 a(0.1, -0.2, 0.05);
  ekf.Predict(ekf.time_s() + dt, a);
  const int n = static_cast<int>(x0.size());
  MatX F = MatX::Identity(n, n);
  F.block<3, 3>(0, 3) = dt * Mat3::Identity();
  MatX Q = MatX::Zero(n, n);
  const double q = f.nav.accel_psd_m2_s3;
  Q.block<3, 3>(0, 0) = q * dt * dt * dt / 3.0 * Mat3::Identity();
  Q.block<3, 3>(0, 3) = Q.block<3, 3>(3, 0) = q * dt * dt / 2.0 * Mat3::Identity();
  Q.block<3, 3>(3, 3) = q * dt * Mat3::Identity();
  VecX x1 = F * x0;
  x1.segment<3>(0) += 0.5 * dt * dt * a;
  x1.segment<3>(3) += dt * a;
  EXPECT_LE((VecX(ekf.state()) - x1).norm(), 1e-12);
  EXPECT_LE((MatX(ekf.covariance()) - (F * P0 * F.transpose() + Q)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(ekf.time_s(), 0.2 + dt);
}

TEST(EkfSlam, PredictBackwardsInTimeAborts) {
  Fixture f;
  EkfSlam ekf(f.nav, f.sensors, f.X_BC);
  ekf.Initialize(1.0, f.p_WB, f.v_WB);
  EXPECT_DEATH(ekf.Predict(0.5), "time went backwards");
}

TEST(EkfSlam, DvlUpdateMatchesReferenceWithNumericJacobian) {
  Fixture f;
  f.nav.model_imu_orientation_noise = false;  // R = sigma^2 I exactly
  EkfSlam ekf = f.Started();
  VecX x = ekf.state();
  MatX P = ekf.covariance();
  const Vec3 z = f.R_WB.transpose() * (f.v_WB + Vec3(0.01, -0.02, 0.005));
  const auto h = [&](const VecX& s) -> VecX { return f.R_WB.transpose() * s.segment<3>(3); };
  const MatX H = NumericJacobian(h, x);
  const double var = std::pow(f.sensors.dvl.velocity_noise_m_s, 2);
  ReferenceUpdate(z - h(x), H, var * MatX::Identity(3, 3), &x, &P);
  ASSERT_EQ(ekf.UpdateDvl(z, f.R_WB), UpdateResult::kAccepted);
  EXPECT_LE((VecX(ekf.state()) - x).norm(), 1e-9);
  EXPECT_LE((MatX(ekf.covariance()) - P).norm(), 1e-9 * P.norm());
}

TEST(EkfSlam, DepthUpdateMatchesReferenceWithNumericJacobian) {
  Fixture f;
  EkfSlam ekf = f.Started();
  VecX x = ekf.state();
  MatX P = ekf.covariance();
  const auto h = [](const VecX& s) -> VecX { return s.segment<1>(2); };
  const MatX H = NumericJacobian(h, x);
  const double z = f.p_WB.z() + 0.015;
  const MatX R = MatX::Constant(1, 1, std::pow(f.sensors.depth.noise_m, 2));
  ReferenceUpdate(VecX::Constant(1, z) - h(x), H, R, &x, &P);
  ASSERT_EQ(ekf.UpdateDepth(z), UpdateResult::kAccepted);
  EXPECT_LE((VecX(ekf.state()) - x).norm(), 1e-9);
  EXPECT_LE((MatX(ekf.covariance()) - P).norm(), 1e-9 * P.norm());
}

TEST(EkfSlam, PanelUpdateMatchesReferenceWithNumericJacobian) {
  Fixture f;
  EkfSlam ekf = f.Started();
  VecX x = ekf.state();
  MatX P = ekf.covariance();
  const int off = ekf.landmark_offset(0);
  ASSERT_EQ(off, kVehicleStateDim);
  // A detection from a slightly different vehicle position and panel heading.
  Fixture g = f;
  g.p_WB += Vec3(0.01, -0.015, 0.005);
  g.heading += 0.01;
  const PanelDetection d = g.TrueDetection();
  const double imu_var = std::pow(DegToRad(f.sensors.imu.orientation_noise_deg), 2);
  const PanelMeasurement m = MakePanelMeasurement(d, f.X_BC, f.R_WB, imu_var, 1.0);
  const auto h = [&](const VecX& s) -> VecX {
    return PredictPanelMeasurement(s.segment<3>(0), s.segment<4>(off), f.R_WB);
  };
  const MatX H = NumericJacobian(h, x);
  ReferenceUpdate(m.z - h(x), H, m.R, &x, &P);
  ASSERT_EQ(ekf.UpdatePanel(d, f.R_WB), UpdateResult::kAccepted);
  EXPECT_LE((VecX(ekf.state()) - x).norm(), 1e-9);
  EXPECT_LE((MatX(ekf.covariance()) - P).norm(), 1e-9 * P.norm());
}

TEST(EkfSlam, LandmarkIsAddedOnlyAtTheFirstDetectionWithCrossCovariances) {
  Fixture f;
  EkfSlam ekf(f.nav, f.sensors, f.X_BC);
  ekf.Initialize(0.0, f.p_WB, f.v_WB);
  ekf.Predict(0.5);
  ekf.UpdateDvl(f.R_WB.transpose() * f.v_WB, f.R_WB);
  ekf.UpdateDepth(f.p_WB.z());
  EXPECT_EQ(ekf.state_dim(), kVehicleStateDim);
  EXPECT_FALSE(ekf.has_landmark(0));
  EXPECT_FALSE(ekf.landmark(0).has_value());

  const VecX x0 = ekf.state();
  const MatX P0 = ekf.covariance();
  const PanelDetection d = f.TrueDetection();
  const double imu_var = std::pow(DegToRad(f.sensors.imu.orientation_noise_deg), 2);
  const PanelMeasurement m = MakePanelMeasurement(d, f.X_BC, f.R_WB, imu_var, 1.0);
  ASSERT_EQ(ekf.UpdatePanel(d, f.R_WB), UpdateResult::kInitialized);
  ASSERT_EQ(ekf.state_dim(), kVehicleStateDim + kLandmarkStateDim);
  EXPECT_LE((VecX(ekf.state().head(6)) - x0).norm(), 1e-15);  // vehicle untouched

  // g(x, z) = landmark; its Jacobians by finite differences.
  const auto gx = [&](const VecX& s) -> VecX {
    return LandmarkFromMeasurement(s.segment<3>(0), m.z, f.R_WB);
  };
  const auto gz = [&](const VecX& z) -> VecX {
    return LandmarkFromMeasurement(x0.segment<3>(0), z, f.R_WB);
  };
  const MatX Gx = NumericJacobian(gx, x0);
  const MatX Gz = NumericJacobian(gz, m.z);
  const MatX P = ekf.covariance();
  EXPECT_LE((P.block(6, 0, 4, 6) - Gx * P0).norm(), 1e-9);
  EXPECT_LE((P.block(0, 6, 6, 4) - (Gx * P0).transpose()).norm(), 1e-9);
  EXPECT_LE((P.block(6, 6, 4, 4) - (Gx * P0 * Gx.transpose() + Gz * m.R * Gz.transpose())).norm(),
            1e-9);
  // The landmark sits where the detection puts it from the vehicle's (predicted) estimate.
  VALVESIM_EXPECT_NEAR_VEC(Vec3(ekf.state().segment<3>(6)),
                           Vec3(f.p_WP + x0.segment<3>(0) - f.p_WB), 1e-9);
  EXPECT_NEAR(ekf.state()(9), f.heading, 1e-9);
  // A second detection updates rather than adding.
  EXPECT_EQ(ekf.UpdatePanel(d, f.R_WB), UpdateResult::kAccepted);
  EXPECT_EQ(ekf.state_dim(), kVehicleStateDim + kLandmarkStateDim);
}

TEST(EkfSlam, PanelMeasurementIsTheInverseOfTheLandmarkModel) {
  Fixture f;
  const Vec4 landmark(f.p_WP.x(), f.p_WP.y(), f.p_WP.z(), f.heading);
  const PanelMeasurement m = MakePanelMeasurement(f.TrueDetection(), f.X_BC, f.R_WB, 0.0, 1.0);
  VALVESIM_EXPECT_NEAR_VEC(m.z, PredictPanelMeasurement(f.p_WB, landmark, f.R_WB), 1e-12);
  VALVESIM_EXPECT_NEAR_VEC(LandmarkFromMeasurement(f.p_WB, m.z, f.R_WB), landmark, 1e-12);
}

// The covariance MakePanelMeasurement reports against the spread of measurements built from
// detections and IMU samples perturbed exactly as the contract says.
TEST(EkfSlam, PanelMeasurementCovarianceMatchesMonteCarlo) {
  Fixture f;
  Rng rng(7, "mc");
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j <= i; ++j) A(i, j) = rng.Normal(0.0, 1.0);
  const Mat6 cov_CP = 1e-5 * (A * A.transpose() + Mat6::Identity());  // full, SPD
  const Eigen::LLT<Mat6> L(cov_CP);
  const double imu_std = DegToRad(0.5);
  const Vec4 landmark(f.p_WP.x(), f.p_WP.y(), f.p_WP.z(), f.heading);
  PanelDetection truth = f.TrueDetection();
  truth.cov_CP = cov_CP;
  const PanelMeasurement nominal =
      MakePanelMeasurement(truth, f.X_BC, f.R_WB, imu_std * imu_std, 1.0);
  const int kSamples = 40000;
  Mat4 sum = Mat4::Zero();
  for (int s = 0; s < kSamples; ++s) {
    Vec6 n;
    for (int i = 0; i < 6; ++i) n(i) = rng.Normal();
    n = L.matrixL() * n;
    const Vec3 dphi = RandomVec3(rng, imu_std);
    PanelDetection d = truth;
    const Mat3 undo = Exp(-n.tail<3>());  // X_CP_true = exp(dtheta) X_CP + dp
    d.X_CP = MakePose(undo * truth.X_CP.linear(), undo * (truth.X_CP.translation() - n.head<3>()));
    const Mat3 R_meas = Exp(-dphi) * f.R_WB;  // R_true = exp(dphi) R_meas
    const PanelMeasurement m = MakePanelMeasurement(d, f.X_BC, R_meas, 0.0, 1.0);
    Vec4 e = m.z - PredictPanelMeasurement(f.p_WB, landmark, R_meas);
    e(3) = WrapAngle(e(3));
    sum += e * e.transpose();
  }
  const Mat4 mc = sum / kSamples;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double scale = std::sqrt(nominal.R(i, i) * nominal.R(j, j));
      EXPECT_NEAR(mc(i, j), nominal.R(i, j), 0.04 * scale) << i << "," << j;
    }
  }
}

TEST(EkfSlam, DvlImuNoiseTermMatchesMonteCarlo) {
  // A fast vehicle (1.5 m/s) so the orientation noise matters; the filter's DVL innovation
  // covariance must equal HPH^T + R with R = sigma^2 I + sigma_phi^2 (R^T [v]x)(R^T [v]x)^T.
  Fixture f;
  f.sensors.imu.orientation_noise_deg = 2.0;
  const Vec3 v_W(1.5, -0.4, 0.2);
  const double sd = f.sensors.dvl.velocity_noise_m_s, sphi = DegToRad(2.0);
  Rng rng(3, "dvl_mc");
  Mat3 sum = Mat3::Zero();
  const int kSamples = 40000;
  for (int s = 0; s < kSamples; ++s) {
    const Mat3 R_meas = Exp(-RandomVec3(rng, sphi)) * f.R_WB;
    const Vec3 z = f.R_WB.transpose() * v_W + RandomVec3(rng, sd);
    const Vec3 e = z - R_meas.transpose() * v_W;
    sum += e * e.transpose();
  }
  const Mat3 Sv = f.R_WB.transpose() * Skew(v_W);
  const Mat3 expected = sd * sd * Mat3::Identity() + sphi * sphi * Sv * Sv.transpose();
  // Through the filter: with P = tiny, the innovation covariance is R; read it from d^2.
  EkfSlam ekf(f.nav, f.sensors, f.X_BC);
  Mat6 P0 = 1e-14 * Mat6::Identity();
  ekf.Initialize(0.0, f.p_WB, v_W, P0);
  const Vec3 y(0.01, -0.02, 0.015);
  ekf.UpdateDvl(f.R_WB.transpose() * v_W + y, f.R_WB);
  EXPECT_NEAR(ekf.last_mahalanobis_sq(), y.dot(expected.inverse() * y), 1e-6);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(sum(i, j) / kSamples, expected(i, j),
                  0.04 * std::sqrt(expected(i, i) * expected(j, j)));
}

TEST(EkfSlam, CovarianceStaysSymmetricPositiveDefiniteUnderHarshUpdates) {
  Fixture f;
  // Near-deterministic measurements (10 um, 10 um/s) against a 10 m prior: the covariance
  // spans ~12 orders of magnitude, where the textbook (I - KH) P update loses symmetry and
  // definiteness.
  f.sensors.dvl.velocity_noise_m_s = 1e-5;
  f.sensors.depth.noise_m = 1e-5;
  f.nav.accel_psd_m2_s3 = 1e-9;
  EkfSlam ekf(f.nav, f.sensors, f.X_BC);
  const Mat6 P0 = Mat6::Identity() * 1e2;
  ekf.Initialize(0.0, f.p_WB, f.v_WB, P0);
  PanelDetection d = f.TrueDetection();
  d.cov_CP = Mat6::Identity() * 1e-10;
  Rng rng(11, "harsh");
  for (int k = 1; k <= 3000; ++k) {
    ekf.Predict(k * 0.01);
    const Mat3 R_WB = RotationFromRpy(rng.Normal(0.0, 0.05), rng.Normal(0.0, 0.05), 0.4);
    ekf.UpdateDvl(R_WB.transpose() * ekf.v_WB_W(), R_WB);
    ekf.UpdateDepth(ekf.p_WB_W().z());
    if (k % 7 == 0) ekf.UpdatePanel(d, f.R_WB);
    const MatX P = ekf.covariance();
    ASSERT_EQ(P, P.transpose()) << "step " << k;
    const double min_eig = Eigen::SelfAdjointEigenSolver<MatX>(P).eigenvalues().minCoeff();
    ASSERT_GT(min_eig, 0.0) << "step " << k;
  }
  EXPECT_TRUE(ekf.has_landmark(0));
}

TEST(EkfSlam, GatesRejectOutliersAndLeaveTheStateUnchanged) {
  Fixture f;
  EkfSlam ekf = f.Started();
  const VecX x0 = ekf.state();
  const MatX P0 = ekf.covariance();
  PanelDetection wrong = f.TrueDetection();
  wrong.X_CP.translation() += Vec3(0.3, 0.0, 0.2);
  EXPECT_EQ(ekf.UpdatePanel(wrong, f.R_WB), UpdateResult::kRejected);
  EXPECT_GT(ekf.last_mahalanobis_sq(), ekf.detection_gate());
  PanelDetection turned = f.TrueDetection();
  turned.X_CP.linear() =
      Eigen::AngleAxisd(0.5, Vec3::UnitY()).toRotationMatrix() * turned.X_CP.linear();
  EXPECT_EQ(ekf.UpdatePanel(turned, f.R_WB), UpdateResult::kRejected);
  EXPECT_EQ(ekf.UpdateDvl(f.R_WB.transpose() * f.v_WB + Vec3(0.5, 0, 0), f.R_WB),
            UpdateResult::kRejected);
  EXPECT_EQ(ekf.UpdateDepth(f.p_WB.z() + 1.0), UpdateResult::kRejected);
  EXPECT_EQ(VecX(ekf.state()), x0);
  EXPECT_EQ(MatX(ekf.covariance()), P0);
  // The truth passes the gate.
  EXPECT_EQ(ekf.UpdatePanel(f.TrueDetection(), f.R_WB), UpdateResult::kAccepted);
  EXPECT_LT(ekf.last_mahalanobis_sq(), ekf.detection_gate());
}

// A push the model did not foresee: the DVL reports a velocity 0.5 m/s off, again and again.
// A pure gate would reject it forever; re-acquisition takes it after the configured count.
TEST(EkfSlam, PersistentDisagreementIsReacquiredAfterTheConfiguredRejections) {
  Fixture f;
  f.nav.dvl_reacquire_after_rejections = 2;
  EkfSlam ekf = f.Started();
  const Vec3 v_true = f.v_WB + Vec3(0.5, 0.0, 0.0);
  const Vec3 z = f.R_WB.transpose() * v_true;
  double t = ekf.time_s();
  for (int i = 0; i < 2; ++i) {
    ekf.Predict(t += 0.2);
    EXPECT_EQ(ekf.UpdateDvl(z, f.R_WB), UpdateResult::kRejected) << i;
  }
  ekf.Predict(t += 0.2);
  const Vec3 p_before = ekf.p_WB_W();
  EXPECT_EQ(ekf.UpdateDvl(z, f.R_WB), UpdateResult::kReacquired);
  EXPECT_LE((ekf.v_WB_W() - v_true).norm(), 0.05);
  // Modelled as a velocity jump at the first rejection 0.4 s ago, the position moves too.
  EXPECT_NEAR(ekf.p_WB_W().x() - p_before.x(), 0.4 * 0.5, 0.05);
  const MatX P = ekf.covariance();
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(P).eigenvalues().minCoeff(), 0.0);
  ekf.Predict(t += 0.2);
  EXPECT_EQ(ekf.UpdateDvl(z, f.R_WB), UpdateResult::kAccepted);

  // Depth and detections, likewise; 0 disables it.
  f.nav.depth_reacquire_after_rejections = 1;
  f.nav.detection_reacquire_after_rejections = 0;
  EkfSlam other = f.Started();
  EXPECT_EQ(other.UpdateDepth(f.p_WB.z() + 0.5), UpdateResult::kRejected);
  EXPECT_EQ(other.UpdateDepth(f.p_WB.z() + 0.5), UpdateResult::kReacquired);
  EXPECT_NEAR(other.p_WB_W().z(), f.p_WB.z() + 0.5, 0.05);
  PanelDetection wrong = f.TrueDetection();
  wrong.X_CP.translation() += Vec3(0.3, 0.0, 0.0);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(other.UpdatePanel(wrong, f.R_WB), UpdateResult::kRejected);
}

TEST(Valves, ComposeMatchesPanelGeometryAndFiniteDifferenceCovariance) {
  PanelParams panel;
  LandmarkEstimate L;
  L.p_WP_W = Vec3(1.4, 0.2, 5.5);
  L.heading_rad = 0.3;
  Eigen::Matrix4d A;
  A << 2, 0.1, 0, 0.2, 0.1, 1, 0.3, 0, 0, 0.3, 1.5, 0.1, 0.2, 0, 0.1, 0.8;
  L.cov = 1e-4 * A * A.transpose();
  const int k = 3;
  const double angle = 0.7, angle_var = 4e-4;
  const ValveEstimate v = ComposeValveEstimate(L, panel, k, angle, angle_var);
  panel.position_W_m = L.p_WP_W;
  panel.heading_deg = RadToDeg(L.heading_rad);
  const Pose3 expected = panel.X_WP() * panel.X_PV(k, angle);
  EXPECT_TRUE(v.X_WV.isApprox(expected, 1e-12));
  // (p, heading, angle) -> (p_WV, log(R_WV R_WV0^T)).
  const auto f = [&](const VecX& u) -> VecX {
    LandmarkEstimate l = L;
    l.p_WP_W = u.head<3>();
    l.heading_rad = u(3);
    const Pose3 X = l.X_WP() * panel.X_PV(k, u(4));
    const Eigen::AngleAxisd aa(X.linear() * v.X_WV.linear().transpose());
    VecX out(6);
    out << X.translation(), aa.angle() * aa.axis();
    return out;
  };
  VecX u(5);
  u << L.p_WP_W, L.heading_rad, angle;
  const MatX J = NumericJacobian(f, u);
  MatX C = MatX::Zero(5, 5);
  C.topLeftCorner(4, 4) = L.cov;
  C(4, 4) = angle_var;
  EXPECT_LE((MatX(v.cov) - J * C * J.transpose()).norm(), 1e-9);
  EXPECT_THROW(ComposeValveEstimate(L, panel, 4, 0.0, 0.0), std::out_of_range);
}

TEST(Valves, AngleTrackerUnwrapsModuloPiAndFiltersTheMeasurements) {
  PanelParams panel;
  panel.valves[1].initial_angle_deg = 170.0;
  NavigationParams nav;
  nav.valve_angle_drift_deg_per_sqrt_s = 0.0;
  ValveAngleTracker t(panel, nav);
  EXPECT_NEAR(t.angle_rad(1), DegToRad(170.0), 1e-12);
  EXPECT_FALSE(t.measured(1));
  const double v0 = std::pow(DegToRad(nav.initial_valve_angle_std_deg), 2);
  const double r = std::pow(DegToRad(nav.valve_angle_std_deg), 2);
  EXPECT_NEAR(t.variance_rad2(1), v0, 1e-15);
  PanelDetection d;
  d.valve_angle_rad = {std::nullopt, DegToRad(5.0), std::nullopt};
  t.Update(0.1, d);  // 5 deg is 185 deg modulo 180: nearest to 170; the Kalman blend of both
  const double gain = v0 / (v0 + r);
  EXPECT_NEAR(t.angle_rad(1), DegToRad(170.0 + gain * 15.0), 1e-12);
  EXPECT_NEAR(t.variance_rad2(1), (1.0 - gain) * v0, 1e-15);
  EXPECT_TRUE(t.measured(1));
  EXPECT_FALSE(t.measured(0));
  const double before = t.angle_rad(1);
  d.valve_angle_rad = {std::nullopt, std::nullopt};
  t.Update(0.2, d);  // nothing measured: the estimate stays
  EXPECT_EQ(t.angle_rad(1), before);
  // Many measurements around 184 deg: the estimate converges there, its variance as r / n.
  for (int i = 0; i < 50; ++i) {
    d.valve_angle_rad = {std::nullopt, DegToRad(4.0 + (i % 2 ? 1.0 : -1.0))};
    t.Update(0.3 + 0.1 * i, d);
  }
  EXPECT_NEAR(RadToDeg(t.angle_rad(1)), 184.0, 0.2);
  EXPECT_LT(t.variance_rad2(1), r / 40.0);
}

TEST(Valves, AngleTrackerDropsAnOutlierButFollowsAValveThatReallyMoved) {
  PanelParams panel;
  NavigationParams nav;
  ValveAngleTracker t(panel, nav);
  PanelDetection d;
  double t_s = 0.0;
  auto measure = [&](double deg) {
    d.valve_angle_rad = {DegToRad(deg)};
    t.Update(t_s += 0.1, d);
  };
  for (int i = 0; i < 20; ++i) measure(i % 2 ? 0.5 : -0.5);
  EXPECT_NEAR(RadToDeg(t.angle_rad(0)), 0.0, 0.3);
  measure(-13.6);  // a jaw taken for the bar
  EXPECT_NEAR(RadToDeg(t.angle_rad(0)), 0.0, 0.3);
  EXPECT_EQ(t.rejected(0), 1);
  measure(0.2);
  // Outliers that disagree with one another never re-initialise it.
  for (int i = 0; i < 3 * nav.valve_angle_reset_after; ++i) measure(i % 2 ? 20.0 : -25.0);
  EXPECT_NEAR(RadToDeg(t.angle_rad(0)), 0.0, 0.3);
  // The valve was turned to 40 deg: after valve_angle_reset_after agreeing outliers, followed.
  for (int i = 0; i < nav.valve_angle_reset_after - 1; ++i) measure(40.0);
  EXPECT_NEAR(RadToDeg(t.angle_rad(0)), 0.0, 0.3);
  measure(40.0);
  EXPECT_NEAR(RadToDeg(t.angle_rad(0)), 40.0, 1e-9);
  EXPECT_NEAR(t.variance_rad2(0), std::pow(DegToRad(nav.valve_angle_std_deg), 2), 1e-15);
}

TEST(DetectionTracker, ReportsFirstDetectionLossAndRecovery) {
  DetectionTracker t(3);
  EXPECT_EQ(t.OnCameraTick(false), DetectionTransition::kNone);  // never seen: not "lost"
  EXPECT_EQ(t.OnCameraTick(true), DetectionTransition::kFirstDetection);
  EXPECT_TRUE(t.in_view());
  EXPECT_EQ(t.OnCameraTick(false), DetectionTransition::kNone);
  EXPECT_EQ(t.OnCameraTick(false), DetectionTransition::kNone);
  EXPECT_EQ(t.OnCameraTick(true), DetectionTransition::kNone);  // a short gap is not a loss
  for (int i = 0; i < 2; ++i) EXPECT_EQ(t.OnCameraTick(false), DetectionTransition::kNone);
  EXPECT_EQ(t.OnCameraTick(false), DetectionTransition::kLost);
  EXPECT_FALSE(t.in_view());
  EXPECT_EQ(t.OnCameraTick(false), DetectionTransition::kNone);
  EXPECT_EQ(t.OnCameraTick(true), DetectionTransition::kRegained);
  EXPECT_STREQ(DetectionTransitionName(DetectionTransition::kLost), "detection_lost");
}

TEST(Navigator, ValveEstimateExistsOnlyAfterTheFirstDetectionAndSurvivesOcclusion) {
  Scenario s;
  s.navigation.landmark_init_detections = 1;  // the consensus has its own tests
  Fixture f;
  Navigator nav(s);
  nav.Start(0.0, f.p_WB, f.v_WB);
  SensorReadings r;
  r.imu = ImuSample{0.0, f.R_WB, Vec3::Zero()};
  nav.OnSensors(r);
  EXPECT_FALSE(nav.valve(1).has_value());
  EXPECT_EQ(nav.OnCamera(0.1, nullptr).update, UpdateResult::kSkipped);
  PanelDetection d = Fixture{}.TrueDetection();
  d.valve_angle_rad.assign(4, std::nullopt);
  d.valve_angle_rad[1] = 0.25;
  // The fixture's vehicle moves at v_WB: at t = 0.1 the detection must be from there.
  Fixture moved = f;
  moved.p_WB += 0.1 * f.v_WB;
  d.X_CP = moved.TrueDetection().X_CP;
  const CameraTickResult first = nav.OnCamera(0.1, &d);
  EXPECT_EQ(first.update, UpdateResult::kInitialized);
  EXPECT_EQ(first.transition, DetectionTransition::kFirstDetection);
  const std::optional<ValveEstimate> v = nav.valve(1);
  ASSERT_TRUE(v.has_value());
  const double std_after_detection = nav.estimate().p_WB_std_m.x();
  EXPECT_TRUE(v->angle_measured);
  ValveAngleTracker angles(s.panel, s.navigation);  // the blend of prior and measurement
  angles.Update(0.1, d);
  EXPECT_NEAR(v->angle_rad, angles.angle_rad(1), 1e-12);
  EXPECT_GT(v->angle_rad, 0.2);
  PanelParams truth = s.panel;
  truth.position_W_m = f.p_WP;
  truth.heading_deg = RadToDeg(f.heading);
  EXPECT_LE(
      (v->X_WV.translation() - (truth.X_WP() * truth.X_PV(1, angles.angle_rad(1))).translation())
          .norm(),
      1e-6);
  // Occluded for a while: the estimate stays, its uncertainty grows with the vehicle's.
  for (int i = 2; i < 30; ++i) nav.OnCamera(0.1 * i, nullptr);
  const std::optional<ValveEstimate> later = nav.valve(1);
  ASSERT_TRUE(later.has_value());
  EXPECT_FALSE(nav.estimate().panel_in_view);
  EXPECT_TRUE(nav.estimate().has_panel);
  EXPECT_FALSE(nav.valve(0)->angle_measured);
  EXPECT_GT(nav.estimate().p_WB_std_m.x(), std_after_detection);
  EXPECT_LE((later->X_WV.translation() - v->X_WV.translation()).norm(), 1e-12);
}

}  // namespace
}  // namespace valvesim
