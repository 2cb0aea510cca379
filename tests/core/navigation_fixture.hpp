#pragma once
// Shared by the filter's and the navigator's tests: a finite-difference Jacobian and a vehicle
// looking at a panel, with the detection it would make and a filter started on it.
#include <Eigen/Core>
#include <functional>

#include "core/navigator.hpp"
#include "test_support.hpp"

namespace valvesim::nav_test {

using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

// Central finite-difference Jacobian of f: R^n -> R^m at x.
inline MatX NumericJacobian(const std::function<VecX(const VecX&)>& f, const VecX& x,
                            double h = 1e-6) {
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

// The filter's layout, Jacobians and noise maps are checked on the constant-velocity model with
// the IMU's samples used raw (x = [p, v, landmarks]); the model-aided disturbance state and the
// attitude filter have tests of their own.
inline NavigationParams ConstantVelocityNavigation() {
  NavigationParams nav;
  nav.model_aided = false;
  nav.attitude_time_constant_s = 0.0;
  return nav;
}

struct Fixture {
  NavigationParams nav = ConstantVelocityNavigation();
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

// The fixture with other navigation parameters.
inline Fixture FixtureWith(const NavigationParams& nav) {
  Fixture f;
  f.nav = nav;
  return f;
}

}  // namespace valvesim::nav_test
