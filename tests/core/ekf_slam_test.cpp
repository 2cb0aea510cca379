// The filter math alone: chi-square helpers, prediction, each update against a reference Kalman
// update with finite-difference Jacobians, landmark augmentation, the noise maps against Monte
// Carlo, Joseph-form safety, gating (the navigation around it: navigator_test.cpp).
#include "core/ekf_slam.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <functional>

#include "core/rng.hpp"
#include "navigation_fixture.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using nav_test::Fixture;
using nav_test::MatX;
using nav_test::NumericJacobian;
using nav_test::VecX;

Vec3 RandomVec3(Rng& rng, double s) {
  const double x = rng.Normal(0.0, s), y = rng.Normal(0.0, s), z = rng.Normal(0.0, s);
  return Vec3(x, y, z);
}

Mat3 Exp(const Vec3& v) {
  const double a = v.norm();
  return a == 0.0 ? Mat3::Identity() : Mat3(Eigen::AngleAxisd(a, v / a).toRotationMatrix());
}

// Reference (textbook) Kalman update x+ = x + K y, P+ = (I - K H) P.
void ReferenceUpdate(const VecX& y, const MatX& H, const MatX& R, VecX* x, MatX* P) {
  const MatX S = H * *P * H.transpose() + R;
  const MatX K = *P * H.transpose() * S.inverse();
  *x += K * y;
  *P = (MatX::Identity(x->size(), x->size()) - K * H) * *P;
}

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
  const double q = f.nav.process_accel_psd_m2_s3();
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

}  // namespace
}  // namespace valvesim
