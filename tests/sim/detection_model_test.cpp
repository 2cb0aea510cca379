// The no-camera detection model: the visibility rule, noise drawn exactly as the reported
// covariance says (detection convention), handle angles, dropouts, outliers, determinism.
#include "sim/detection_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace valvesim {
namespace {

Pose3 VehicleAt(const Vec3& p_WB, double yaw_rad) {
  return MakePose(RotationFromRpy(0.0, 0.0, yaw_rad), p_WB);
}

// The test geometry, pinned here rather than taken from the defaults: vehicle at (0, 0, 5)
// facing north, panel 1.45 m ahead and 0.55 m below, the PANDORA camera mount.
const Vec3 kStart(0.0, 0.0, 5.0);

Scenario TestScenario() {
  Scenario s;
  s.panel.position_W_m = Vec3(1.45, 0.0, 5.55);
  s.panel.heading_deg = 0.0;
  s.panel.valves = DefaultValves();
  s.camera = CameraParams{};
  s.camera.mount_position_B_m = Vec3(0.6, 0.0, 0.2);
  s.camera.tilt_down_deg = 15.0;
  return s;
}

TEST(DetectionModel, VisibilityRule) {
  Scenario s = TestScenario();
  const DetectionModel m(s);
  EXPECT_TRUE(m.Visible(VehicleAt(kStart, 0.0)));
  EXPECT_FALSE(m.Visible(VehicleAt(kStart, kPi)));             // behind the camera
  EXPECT_FALSE(m.Visible(VehicleAt(kStart, DegToRad(40.0))));  // outside the 64 deg HFOV
  EXPECT_TRUE(m.Visible(VehicleAt(kStart, DegToRad(10.0))));
  EXPECT_TRUE(m.Visible(VehicleAt(kStart - Vec3(1.0, 0, 0), 0.0)));   // 2.5 m
  EXPECT_FALSE(m.Visible(VehicleAt(kStart - Vec3(3.0, 0, 0), 0.0)));  // beyond max_range_m
  // A camera aimed straight at the panel centre from 1.2 m, along a ray 70 deg (then 50 deg)
  // off the panel normal.
  const auto aimed = [&](double incidence_deg) {
    const double a = DegToRad(incidence_deg);
    const Vec3 ray(std::cos(a), std::sin(a), 0.0);  // camera to panel, horizontal
    Mat3 R_WC;
    R_WC.col(2) = ray;
    R_WC.col(1) = Vec3::UnitZ();
    R_WC.col(0) = R_WC.col(1).cross(R_WC.col(2));
    const Pose3 X_WC = MakePose(R_WC, s.panel.position_W_m - 1.2 * ray);
    return Pose3(X_WC * s.camera.X_BC().inverse());
  };
  EXPECT_TRUE(m.Visible(aimed(50.0)));
  const Pose3 X_WB = aimed(70.0);
  EXPECT_FALSE(m.Visible(X_WB));
  s.sensors.detection_model.max_incidence_deg = 89.0;
  EXPECT_TRUE(DetectionModel(s).Visible(X_WB));
}

TEST(DetectionModel, NoiseMatchesTheReportedCovariance) {
  Scenario s = TestScenario();
  s.camera.model_position_noise_m = 0.02;
  s.camera.model_yaw_noise_deg = 2.0;
  DetectionModel m(s);
  const Pose3 X_WB = VehicleAt(kStart + Vec3(0.1, -0.1, 0.05), 0.1);
  const Pose3 X_CP_true = m.TrueX_CP(X_WB);
  const std::vector<double> angles = {0.0, 0.0, 0.0, 0.0};
  const int n = 20000;
  Mat6 sum = Mat6::Zero();
  Mat6 reported = Mat6::Zero();
  for (int i = 0; i < n; ++i) {
    const std::optional<PanelDetection> d = m.Detect(X_WB, angles);
    ASSERT_TRUE(d.has_value());
    reported = d->cov_CP;
    // Recover (dp, dtheta) from X_CP_true = exp(dtheta) X_CP + dp.
    const Eigen::AngleAxisd aa(X_CP_true.linear() * d->X_CP.linear().transpose());
    const Vec3 dtheta = aa.angle() * aa.axis();
    const Vec3 dp = X_CP_true.translation() - aa.toRotationMatrix() * d->X_CP.translation();
    Vec6 e;
    e << dp, dtheta;
    sum += e * e.transpose();
  }
  const Mat6 mc = sum / n;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double scale = std::sqrt(reported(i, i) * reported(j, j));
      EXPECT_NEAR(mc(i, j), reported(i, j), 0.04 * scale) << i << "," << j;
    }
  }
  EXPECT_NEAR(reported(5, 5), std::pow(DegToRad(2.0), 2), 1e-15);
}

TEST(DetectionModel, ThePanelCentreErrsByThePositionNoiseAtAnyDistance) {
  // The rotation noise turns the panel about its own centre, as a pose estimate errs: it must
  // not swing the centre by the range times the angle (2 deg at 1.4 m would be 5 cm).
  Scenario s = TestScenario();
  s.camera.model_position_noise_m = 0.004;
  s.camera.model_yaw_noise_deg = 2.0;
  DetectionModel m(s);
  const std::vector<double> angles = {0.0, 0.0, 0.0, 0.0};
  for (const double back_m : {0.0, 0.8}) {
    const Pose3 X_WB = VehicleAt(kStart - Vec3(back_m, 0.0, 0.0), 0.0);
    const Vec3 p_true = m.TrueX_CP(X_WB).translation();
    Vec3 sum_sq = Vec3::Zero();
    const int n = 4000;
    for (int i = 0; i < n; ++i) {
      const std::optional<PanelDetection> d = m.Detect(X_WB, angles);
      ASSERT_TRUE(d.has_value());
      sum_sq += (d->X_CP.translation() - p_true).cwiseAbs2();
    }
    const Vec3 std_m = (sum_sq / n).cwiseSqrt();
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(std_m[a], 0.004, 0.0004) << "axis " << a;
  }
}

TEST(DetectionModel, ValveAnglesAreNoisyModuloPiAndOnlyForValvesInTheImage) {
  Scenario s = TestScenario();
  DetectionModel m(s);
  const std::vector<double> angles = {0.2, kPi - 0.001, -0.5, 3.0 * kPi / 2.0};
  double sum2 = 0.0;
  const int n = 5000;
  for (int i = 0; i < n; ++i) {
    const std::optional<PanelDetection> d = m.Detect(VehicleAt(kStart, 0.0), angles);
    ASSERT_TRUE(d.has_value());
    ASSERT_EQ(d->valve_angle_rad.size(), 4u);
    for (int k = 0; k < 4; ++k) {
      ASSERT_TRUE(d->valve_angle_rad[k].has_value());
      const double a = *d->valve_angle_rad[k];
      EXPECT_GE(a, 0.0);
      EXPECT_LT(a, kPi);
      double e = std::fmod(a - angles[k], kPi);
      e -= kPi * std::round(e / kPi);
      sum2 += e * e;
    }
  }
  EXPECT_NEAR(std::sqrt(sum2 / (4 * n)), DegToRad(1.0), 0.03 * DegToRad(1.0));
  // Turned 15 deg east: the panel centre is near the image's left edge and the westmost
  // valve (x_P = -0.25 m) outside it.
  const Pose3 X_WB = VehicleAt(kStart, DegToRad(15.0));
  ASSERT_TRUE(m.Visible(X_WB));
  const std::optional<PanelDetection> d = m.Detect(X_WB, angles);
  ASSERT_TRUE(d.has_value());
  EXPECT_FALSE(d->valve_angle_rad[0].has_value());
  EXPECT_TRUE(d->valve_angle_rad[3].has_value());
}

TEST(DetectionModel, DropoutsAndOutliersAtTheirRates) {
  Scenario s = TestScenario();
  s.sensors.detection_model.dropout_probability = 0.2;
  s.sensors.detection_model.outlier_probability = 0.1;
  DetectionModel m(s);
  const Pose3 X_WB = VehicleAt(kStart, 0.0);
  const Pose3 X_CP_true = m.TrueX_CP(X_WB);
  int dropped = 0, outliers = 0;
  const int n = 10000;
  PanelDetection d;
  for (int i = 0; i < n; ++i) {
    if (!m.Detect(X_WB, {}, &d)) {
      ++dropped;
      EXPECT_FALSE(m.last_was_outlier());
      continue;
    }
    const double error = (d.X_CP.translation() - X_CP_true.translation()).norm();
    if (m.last_was_outlier()) {
      ++outliers;
      EXPECT_GT(error, 0.5 - 0.1);  // offset 0.5 m plus 1 cm noise
    } else {
      EXPECT_LT(error, 0.1);
    }
  }
  EXPECT_NEAR(dropped, 0.2 * n, 4 * std::sqrt(n * 0.2 * 0.8));
  EXPECT_NEAR(outliers, 0.1 * 0.8 * n, 4 * std::sqrt(n * 0.08 * 0.92));
}

TEST(DetectionModel, DeterministicPerSeedAndSequenceIndependentOfVisibility) {
  Scenario s = TestScenario();
  s.seed = 9;
  DetectionModel a(s), b(s);
  const std::vector<double> angles = {0.0, 0.1, 0.2, 0.3};
  for (int i = 0; i < 50; ++i) {
    // b looks away every other tick; draws per call are fixed, so a and b stay in step.
    const bool away = i % 2 == 1;
    const std::optional<PanelDetection> da = a.Detect(VehicleAt(kStart, 0.0), angles);
    const std::optional<PanelDetection> db = b.Detect(VehicleAt(kStart, away ? kPi : 0.0), angles);
    ASSERT_TRUE(da.has_value());
    EXPECT_EQ(db.has_value(), !away);
    if (db) {
      EXPECT_EQ(da->X_CP.matrix(), db->X_CP.matrix());
      EXPECT_EQ(da->valve_angle_rad, db->valve_angle_rad);
    }
  }
}

TEST(DetectionModel, ScenarioCheckRejectsARangeTheModelCanNeverSee) {
  Scenario s = TestScenario();
  s.camera.mode = "model";
  s.sensors.detection_model.max_range_m = 0.01;  // below camera.near_m = 0.05
  std::vector<ScenarioIssue> issues = ValidateScenario(s);
  const auto it = std::find_if(issues.begin(), issues.end(), [](const ScenarioIssue& i) {
    return i.path == "/sensors/detection_model/max_range_m";
  });
  ASSERT_NE(it, issues.end());
  EXPECT_NE(it->message.find("expected max_range_m > camera.near_m"), std::string::npos)
      << it->message;
  EXPECT_NE(it->message.find("got max_range_m = 0.01 <= near_m = 0.05"), std::string::npos)
      << it->message;
  s.camera.mode = "render";  // only the model uses it
  issues = ValidateScenario(s);
  EXPECT_EQ(std::count_if(issues.begin(), issues.end(),
                          [](const ScenarioIssue& i) {
                            return i.path == "/sensors/detection_model/max_range_m";
                          }),
            0);
}

}  // namespace
}  // namespace valvesim
