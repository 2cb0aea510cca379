// The navigation around the filter (core/navigator.cpp): the valve composition against the
// panel geometry and finite differences, the handle-angle trackers, the detection tracker's
// events and the Navigator through an occlusion.
#include "core/navigator.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "navigation_fixture.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using nav_test::Fixture;
using nav_test::MatX;
using nav_test::NumericJacobian;
using nav_test::VecX;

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

// Model-aided prediction: the commanded force moves the predicted velocity by the vehicle
// model's acceleration (the disturbance estimate starts at zero); without model aiding the
// prediction keeps a constant velocity whatever is commanded.
TEST(Navigator, ModelAidedPredictionFollowsTheCommandedForce) {
  for (const bool aided : {false, true}) {
    Scenario s;
    s.navigation.model_aided = aided;
    Navigator nav(s);
    nav.OnCommand(0.001, Vec3(30.0, 0.0, 0.0));  // before Start: ignored
    nav.Start(0.0, Vec3(0.0, 0.0, 5.0), Vec3::Zero());
    SensorReadings r;
    r.imu = ImuSample{};  // level, facing north
    nav.OnSensors(r);
    CommandedAcceleration model(s.vehicle, s.arm);
    double v_expected = 0.0;
    const double dt = 0.001;
    for (int i = 1; i <= 500; ++i) {
      nav.OnCommand(dt, Vec3(30.0, 0.0, 0.0));
      v_expected +=
          dt *
          model.Step(dt, Vec3(30.0, 0.0, 0.0), Mat3::Identity(), Vec3(v_expected, 0.0, 0.0)).x();
      nav.OnCamera(i * dt, nullptr);  // predicts to t
    }
    const double v = nav.ekf().v_WB_W().x();
    if (aided) {
      // 0.5 s of 30 N through the thrusters' lag on ~154 kg: about 7 cm/s.
      EXPECT_NEAR(v, v_expected, 1e-3 * v_expected) << "aided";
      EXPECT_GT(v, 0.05);
    } else {
      EXPECT_EQ(v, 0.0) << "constant velocity";
    }
  }
}

}  // namespace
}  // namespace valvesim
