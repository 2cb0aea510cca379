#include "core/arm_ik.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <vector>

#include "allocation_counter.hpp"  // the hot paths allocate nothing
#include "core/rng.hpp"
#include "core/vehicle_model.hpp"

namespace valvesim {

void PrintTo(IkVerdict v, std::ostream* os) { *os << IkVerdictName(v); }

namespace {

ArmJoints RandomJoints(Rng& rng, const ArmParams& arm, double margin = 0.0) {
  return {rng.Uniform(arm.slew.min_rad + margin, arm.slew.max_rad - margin),
          rng.Uniform(arm.elevation.min_rad + margin, arm.elevation.max_rad - margin),
          rng.Uniform(arm.elbow.min_rad + margin, arm.elbow.max_rad - margin),
          rng.Uniform(-kPi, kPi)};
}

TEST(ArmIk, ForwardOfInverseIsIdentityOnTenThousandReachablePoints) {
  const ArmParams arm;
  const ArmIk ik(arm);
  Rng rng(21, "arm_ik/round_trip");
  double worst_m = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const ArmJoints q = RandomJoints(rng, arm);
    const Vec3 p = X_AE(arm, q).translation();
    const IkSolutions s = ik.Solve(p, 0.0, 0.0, q[3]);
    ASSERT_EQ(s.verdict, IkVerdict::kReachable) << q.transpose();
    ASSERT_GE(s.count, 1);
    bool found_q = false;
    for (int j = 0; j < s.count; ++j) {
      EXPECT_TRUE(ik.WithinLimits(s.q[j], 0.0));
      const double err = (X_AE(arm, s.q[j]).translation() - p).norm();
      worst_m = std::max(worst_m, err);
      found_q = found_q || (s.q[j] - q).head<3>().norm() < 1e-7;
    }
    EXPECT_TRUE(found_q) << "the configuration that produced the point is among the solutions";
    EXPECT_LT((s.q[ArmIk::ClosestIndex(s, q)] - q).head<3>().norm(), 1e-7);
  }
  EXPECT_LT(worst_m, 1e-9);
  RecordProperty("worst_fk_ik_error_m", std::to_string(worst_m));
}

TEST(ArmIk, FarPointsAreOutOfReach) {
  const ArmIk ik{ArmParams{}};
  Rng rng(22, "arm_ik/far");
  for (int i = 0; i < 1000; ++i) {
    Vec3 dir(rng.Normal(), rng.Normal(), rng.Normal());
    dir.normalize();
    // The elevation joint turns with the slew on a circle of radius 0.1065 m about A's origin:
    // this far from A, no link of that length reaches.
    const Vec3 p = (ik.max_reach_m() + 0.1065 + rng.Uniform(1e-6, 1.0)) * dir;
    const IkSolutions s = ik.Solve(p);
    EXPECT_EQ(s.verdict, IkVerdict::kOutOfReach) << p.transpose();
    EXPECT_EQ(s.count, 0);
  }
  EXPECT_EQ(ik.Solve(Vec3(0.1065 + ik.max_reach_m() + 1e-6, 0, 0)).verdict, IkVerdict::kOutOfReach);
}

TEST(ArmIk, GeometricallyReachablePointsBeyondALimitNameTheJoint) {
  const ArmParams arm;
  const ArmIk ik(arm);
  struct Case {
    ArmJoints q;
    int joint;
  };
  // Elbow straighter than its 0.645 rad limit; slew beyond -0.43; elevation beyond 1.45.
  const Case cases[] = {{ArmJoints(0.2, 0.6, 0.9, 0), 2},
                        {ArmJoints(0.2, 0.2, 1.1, 0), 2},
                        {ArmJoints(-0.7, 0.8, 0.0, 0), 0},
                        {ArmJoints(-1.0, 1.0, -0.5, 0), 0},
                        {ArmJoints(0.3, 1.62, -0.3, 0), 1}};
  for (const Case& c : cases) {
    const IkSolutions s = ik.Solve(X_AE(arm, c.q).translation());
    EXPECT_EQ(s.verdict, IkVerdict::kJointLimit) << c.q.transpose();
    EXPECT_EQ(s.limiting_joint, c.joint) << c.q.transpose() << " " << DescribeIk(s);
  }
  EXPECT_EQ(DescribeIk(ik.Solve(X_AE(arm, cases[0].q).translation())), "joint_limit (elbow)");
}

TEST(ArmIk, MarginShrinksTheWorkspace) {
  const ArmParams arm;
  const ArmIk ik(arm);
  // Right at the elbow's upper limit: reachable, but not with a margin.
  const Vec3 p = X_AE(arm, ArmJoints(0.1, 0.9, arm.elbow.max_rad, 0)).translation();
  EXPECT_EQ(ik.Solve(p).verdict, IkVerdict::kReachable);
  const IkSolutions with_margin = ik.Solve(p, 0.02);
  EXPECT_EQ(with_margin.verdict, IkVerdict::kJointLimit);
  EXPECT_EQ(with_margin.limiting_joint, 2);
}

// Dense samples of the feasible configurations, to check claims about the reachable set
// independently of the closed forms.
std::vector<Vec3> SampleWorkspace(const ArmParams& arm, const ArmIk& ik, int n) {
  std::vector<Vec3> cloud;
  cloud.reserve(static_cast<std::size_t>(n * n * n));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (int k = 0; k < n; ++k) {
        const auto lerp = [n](const JointParams& jp, int m) {
          return jp.min_rad + (jp.max_rad - jp.min_rad) * m / (n - 1.0);
        };
        cloud.push_back(ik.ToolPosition_A(
            ArmJoints(lerp(arm.slew, i), lerp(arm.elevation, j), lerp(arm.elbow, k), 0.0)));
      }
    }
  }
  return cloud;
}

TEST(ArmIk, ClosestFeasibleIsNoFartherThanAnySampledConfiguration) {
  const ArmParams arm;
  const ArmIk ik(arm);
  const std::vector<Vec3> cloud = SampleWorkspace(arm, ik, 48);
  Rng rng(23, "arm_ik/closest");
  int unreachable = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p(rng.Uniform(-0.3, 0.8), rng.Uniform(-0.6, 0.8), rng.Uniform(-0.6, 0.6));
    const ArmJoints q = ik.ClosestFeasible(p, 0.0);
    ASSERT_TRUE(ik.WithinLimits(q, 0.0)) << q.transpose();
    const double claimed = (ik.ToolPosition_A(q) - p).norm();
    double sampled = std::numeric_limits<double>::infinity();
    for (const Vec3& c : cloud) sampled = std::min(sampled, (c - p).norm());
    EXPECT_LE(claimed, sampled + 1e-9) << p.transpose();
    const IkVerdict verdict = ik.Solve(p).verdict;
    if (verdict == IkVerdict::kReachable) {
      EXPECT_LT(claimed, 1e-9) << p.transpose();
    } else {
      ++unreachable;
      EXPECT_GT(claimed, 1e-9) << p.transpose();
    }
  }
  EXPECT_GT(unreachable, 100);  // the box holds both kinds of points
}

TEST(ArmIk, ApproachConfigurationRealisesAReachablePose) {
  const ArmParams arm;
  const ArmIk ik(arm);
  Rng rng(24, "arm_ik/approach");
  for (int i = 0; i < 2000; ++i) {
    const ArmJoints q = RandomJoints(rng, arm, 0.05);
    const Vec3 p = ik.ToolPosition_A(q);
    const ArmJoints a = ik.ApproachConfiguration(p, ApproachAxis_A(q), 0.05);
    EXPECT_LT((ik.ToolPosition_A(a) - p).norm(), 1e-9) << q.transpose();
    EXPECT_LT((ApproachAxis_A(a) - ApproachAxis_A(q)).norm(), 1e-9) << q.transpose();
    EXPECT_TRUE(ik.WithinLimits(a, 0.05 - 1e-12));
  }
}

TEST(ArmIk, ApproachConfigurationKeepsThePitchWhenThePositionIsOff) {
  const ArmParams arm;
  const ArmIk ik(arm);
  const Vec3 forward = Vec3::UnitX();
  // 0.3 m beyond the arm, straight ahead: the arm still points E forward.
  const ArmJoints a = ik.ApproachConfiguration(Vec3(0.75, 0.0, -0.3), forward, 0.08);
  EXPECT_LT((ApproachAxis_A(a) - forward).norm(), 1e-12);
  EXPECT_TRUE(ik.WithinLimits(a, 0.08 - 1e-12));
}

TEST(ArmIk, RollTurnsTheJawsToTheDesiredOrientation) {
  const ArmParams arm;
  Rng rng(25, "arm_ik/roll");
  for (int i = 0; i < 1000; ++i) {
    const ArmJoints q = RandomJoints(rng, arm);
    const double reference = rng.Uniform(-10.0, 10.0);
    const double roll = ArmIk::RollFor(q, R_AE(q), reference);
    EXPECT_NEAR(WrapAngle(roll - q[3]), 0.0, 1e-9);
    EXPECT_LE(std::abs(roll - reference), kPi + 1e-12);
    // A desired orientation off the reachable approach: the jaws still align best.
    const Mat3 tilt = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const double r2 = ArmIk::RollFor(q, tilt * R_AE(q), 0.0);
    ArmJoints q2 = q;
    double best = 1e9;
    for (int k = 0; k < 360; ++k) {
      q2[3] = k * kPi / 180.0;
      best = std::min(best, (R_AE(q2).col(0) - (tilt * R_AE(q)).col(0)).norm());
    }
    q2[3] = r2;
    EXPECT_LE((R_AE(q2).col(0) - (tilt * R_AE(q)).col(0)).norm(), best + 1e-9);
  }
}

TEST(ArmIk, NonPlanarGeometryIsRejectedWithTheField) {
  ArmParams arm;
  arm.tool_offset_m = Vec3(0.01, 0.0, 0.05);
  try {
    ArmIk ik(arm);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("arm.tool_offset_m[0]"));
  }
}

TEST(ArmIk, SolvingDoesNotAllocate) {
  const ArmParams arm;
  const ArmIk ik(arm);
  const Vec3 p = X_AE(arm, ArmJoints(0.1, 1.0, 0.2, 0.0)).translation();
  g_allocations = 0;
  g_count_allocations = true;
  const IkSolutions s = ik.Solve(p);
  const ArmJoints c = ik.ClosestFeasible(p + Vec3(0.4, 0, 0), 0.05);
  const ArmJoints a = ik.ApproachConfiguration(p, Vec3::UnitX(), 0.05);
  g_count_allocations = false;
  EXPECT_EQ(g_allocations, 0);
  EXPECT_EQ(s.verdict, IkVerdict::kReachable);
  EXPECT_TRUE(c.allFinite() && a.allFinite());
}

TEST(ArmIk, NominalHoverReachesTheGraspWithMargin) {
  const ArmParams arm;
  const PanelParams panel;
  const int valve = 1;
  const Pose3 X_WB = NominalHoverX_WB(arm, panel, valve);
  EXPECT_TRUE(X_WB.linear().isIdentity(1e-12));  // facing the panel (heading 0), level
  for (double angle : {0.0, 0.7, -1.2, kPi / 2}) {
    const Pose3 X_WV = panel.X_WP() * panel.X_PV(valve, angle);
    const ArmJoints q = NominalGraspJoints(angle);
    const Pose3 X_VE = X_WV.inverse() * X_WB * X_BE(arm, q);
    EXPECT_LT(X_VE.translation().norm(), 1e-12);
    EXPECT_LT(RotationAngle(X_VE.linear()), 1e-12);
  }
  const ArmIk ik(arm);
  const ArmJoints q = NominalGraspJoints(0.0);
  EXPECT_TRUE(ik.WithinLimits(q, 0.15));
  // The default panel is where the vehicle's default pose is the nominal hover.
  EXPECT_LT((X_WB.translation() - VehicleParams{}.initial_position_W_m).norm(), 1e-3);
  // Work area (paper: 1.22-1.32 m vehicle to valve): measured to the valve on the panel face.
  const Vec3 p_BV_face = X_WB.inverse() * (panel.X_WP() * Vec3(0.0, -0.125, 0.0));
  EXPECT_GT(p_BV_face.norm(), 1.22);
  EXPECT_LT(p_BV_face.norm(), 1.32);
  RecordProperty("vehicle_to_valve_on_face_m", std::to_string(p_BV_face.norm()));
}

}  // namespace
}  // namespace valvesim
