#include "core/frames.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/camera_model.hpp"
#include "core/panel_model.hpp"
#include "core/rng.hpp"

namespace valvesim {
namespace {

TEST(Frames, RpyRoundTripsAwayFromGimbalLock) {
  Rng rng(7, "frames_test");
  for (int i = 0; i < 1000; ++i) {
    const Vec3 rpy(rng.Uniform(-3.1, 3.1), rng.Uniform(-1.5, 1.5), rng.Uniform(-3.1, 3.1));
    const Vec3 back = RpyFromRotation(RotationFromRpy(rpy));
    EXPECT_LT((back - rpy).norm(), 1e-12) << rpy.transpose();
  }
}

TEST(Frames, RpyIsIntrinsicZYX) {
  // Yaw of 90 deg turns x_B (forward) to east (+y_W) in NED.
  const Mat3 R = RotationFromRpy(0.0, 0.0, kPi / 2);
  EXPECT_LT((R * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
  // Pitch up (positive) lifts the nose: forward axis gains -z (up in NED).
  const Mat3 P = RotationFromRpy(0.0, 0.3, 0.0);
  EXPECT_LT((P * Vec3::UnitX()).z(), 0.0);
}

TEST(Frames, WrapAndUnwrap) {
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(UnwrapNear(-3.1, 3.1), 2 * kPi - 3.1, 1e-12);
  EXPECT_NEAR(UnwrapNear(0.2, 12.6), 0.2 + 4 * kPi, 1e-12);
}

// WrapAngle skips std::remainder below 9 rad; the result must be the library's, bit for bit
// (the sign of a zero included), on both sides of every boundary of the shortcut.
TEST(Frames, WrapAngleIsTheLibraryRemainderBitForBit) {
  const auto library = [](double a) {
    double r = std::remainder(a, 2.0 * kPi);
    if (r <= -kPi) r += 2.0 * kPi;
    return r;
  };
  const auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  std::vector<double> angles;
  for (double edge : {0.0, kPi, 2.0 * kPi, 9.0, 3.0 * kPi, 4.0 * kPi}) {
    for (double sign : {1.0, -1.0}) {
      double up = sign * edge, down = sign * edge;
      for (int i = 0; i < 200;
           ++i, up = std::nextafter(up, 100.0), down = std::nextafter(down, -100.0)) {
        angles.push_back(up);
        angles.push_back(down);
      }
    }
  }
  Rng rng(11, "frames_test");
  for (int i = 0; i < 100000; ++i) angles.push_back(rng.Uniform(-12.0, 12.0));
  for (double a : angles) EXPECT_TRUE(same_bits(WrapAngle(a), library(a))) << a;
  EXPECT_TRUE(std::isnan(WrapAngle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(WrapAngle(std::numeric_limits<double>::infinity())));
}

TEST(Frames, PanelFrameFacesAViewerLookingAlongItsHeading) {
  PanelParams panel;
  panel.heading_deg = 0.0;
  const Mat3 R_WP = panel.R_WP();
  EXPECT_LT((R_WP.col(2) - Vec3::UnitX()).norm(), 1e-15);  // z_P into the panel = north
  EXPECT_LT((R_WP.col(1) - Vec3::UnitZ()).norm(), 1e-15);  // y_P down
  EXPECT_LT((R_WP.col(0) - Vec3::UnitY()).norm(), 1e-15);  // x_P to the viewer's right = east
  EXPECT_NEAR(R_WP.determinant(), 1.0, 1e-15);
  panel.heading_deg = 90.0;
  EXPECT_LT((panel.R_WP().col(2) - Vec3::UnitY()).norm(), 1e-15);
}

TEST(Frames, ValveFrameSitsOnTheCrossBarInFrontOfTheFace) {
  PanelParams panel;
  const Pose3 X_PV = panel.X_PV(1, kPi / 2);
  EXPECT_LT((X_PV.translation() - Vec3(0.0, -0.125, -panel.stem_length_m)).norm(), 1e-15);
  EXPECT_LT((X_PV.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
}

TEST(Frames, CameraLooksForwardAndTiltsDown) {
  CameraParams camera;
  camera.tilt_down_deg = 15.0;
  const Mat3 R_BC = camera.R_BC();
  EXPECT_NEAR(R_BC.determinant(), 1.0, 1e-15);
  const Vec3 optical_axis_B = R_BC.col(2);
  EXPECT_NEAR(optical_axis_B.x(), std::cos(DegToRad(15.0)), 1e-15);
  EXPECT_NEAR(optical_axis_B.z(), std::sin(DegToRad(15.0)), 1e-15);  // +z_B is down
  EXPECT_LT((R_BC.col(0) - Vec3::UnitY()).norm(), 1e-15);            // image x to starboard
}

}  // namespace
}  // namespace valvesim
