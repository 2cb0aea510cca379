// The landmark consensus alone (agreement of candidates in W), then through the Navigator: a
// first sighting that is an outlier never becomes the map, and a wrong map is re-initialised
// from detections that agree with one another but not with it.
#include "core/landmark_consensus.hpp"

#include <gtest/gtest.h>

#include "core/navigator.hpp"
#include "core/rng.hpp"

namespace valvesim {
namespace {

LandmarkCandidate Candidate(double x, double heading_rad, double std_m = 0.01) {
  LandmarkCandidate c;
  c.landmark << x, 0.5, 5.5, heading_rad;
  c.cov = Eigen::Vector4d(std_m * std_m, std_m * std_m, std_m * std_m, 1e-4).asDiagonal();
  return c;
}

constexpr double kGate4dof = 18.47;  // chi-square 0.999, 4 dof

TEST(LandmarkConsensus, AgreesOnlyWhenTheLastNCandidatesAgreePairwise) {
  LandmarkConsensus c(3, kGate4dof);
  EXPECT_FALSE(c.Add(Candidate(1.60, 0.30)));
  EXPECT_FALSE(c.Add(Candidate(1.61, 0.30)));
  EXPECT_TRUE(c.Add(Candidate(1.59, 0.31)));
  // An outlier breaks the agreement until it has left the window of the last three.
  EXPECT_FALSE(c.Add(Candidate(2.10, 0.30)));
  EXPECT_FALSE(c.Add(Candidate(1.60, 0.30)));
  EXPECT_FALSE(c.Add(Candidate(1.60, 0.30)));
  EXPECT_TRUE(c.Add(Candidate(1.61, 0.30)));
  c.Clear();
  EXPECT_EQ(c.size(), 0);
  EXPECT_FALSE(c.Add(Candidate(1.60, 0.30)));
}

TEST(LandmarkConsensus, DistanceWrapsTheHeadingAndScalesWithTheCovariances) {
  const LandmarkCandidate a = Candidate(1.0, kPi - 0.005), b = Candidate(1.0, -kPi + 0.005);
  EXPECT_NEAR(LandmarkConsensus::DistanceSq(a, b), 0.01 * 0.01 / 2e-4, 1e-9);
  const LandmarkCandidate far = Candidate(1.05, 0.0), near = Candidate(1.0, 0.0);
  EXPECT_NEAR(LandmarkConsensus::DistanceSq(far, near), 0.05 * 0.05 / 2e-4, 1e-9);
  EXPECT_NEAR(LandmarkConsensus::DistanceSq(Candidate(1.05, 0.0, 0.1), Candidate(1.0, 0.0, 0.1)),
              0.05 * 0.05 / 2e-2, 1e-9);
}

// A static vehicle looking at a static panel; detections exact but for the ones we falsify.
struct Bench {
  Scenario s;
  Mat3 R_WB = RotationFromRpy(0.0, 0.0, 0.1);
  Vec3 p_WB = Vec3(0.0, 0.0, 5.0);
  Vec3 p_WP = Vec3(1.3, 0.1, 5.2);
  double heading = 0.1;
  Navigator nav;
  double t = 0.0;

  explicit Bench(const Scenario& scenario = Scenario{}) : s(scenario), nav(s) {
    nav.Start(0.0, p_WB, Vec3::Zero());
    SensorReadings r;
    r.imu = ImuSample{0.0, R_WB, Vec3::Zero()};
    nav.OnSensors(r);
  }
  PanelDetection Detection(const Vec3& offset_W = Vec3::Zero()) const {
    const Pose3 X_WC = MakePose(R_WB, p_WB) * s.camera.X_BC();
    PanelDetection d;
    d.X_CP = X_WC.inverse() * MakePose(PanelRotation(heading), p_WP + offset_W);
    d.cov_CP = (Vec6() << 4e-6, 4e-6, 1e-5, 1e-4, 1e-4, 1e-4).finished().asDiagonal();
    return d;
  }
  // One camera tick, the DVL and depth sensors sampled just before it (a still vehicle).
  UpdateResult Tick(const PanelDetection& d) {
    t += 0.1;
    SensorReadings r;
    r.imu = ImuSample{t, R_WB, Vec3::Zero()};
    r.dvl = DvlSample{t, Vec3::Zero()};
    r.depth = DepthSample{t, p_WB.z()};
    nav.OnSensors(r);
    return nav.OnCamera(t, &d).update;
  }
  double LandmarkErrorM() const { return (nav.ekf().landmark(0)->p_WP_W - p_WP).norm(); }
};

TEST(Navigator, AFirstSightingThatIsAnOutlierDoesNotBecomeTheLandmark) {
  Bench b;
  EXPECT_EQ(b.Tick(b.Detection(Vec3(0.3, -0.3, 0.2))), UpdateResult::kPending);  // the outlier
  EXPECT_EQ(b.Tick(b.Detection()), UpdateResult::kPending);
  EXPECT_EQ(b.Tick(b.Detection()), UpdateResult::kPending);
  EXPECT_FALSE(b.nav.ekf().has_landmark(0));
  EXPECT_EQ(b.Tick(b.Detection()), UpdateResult::kInitialized);  // three in a row agree
  EXPECT_LT(b.LandmarkErrorM(), 1e-3);
}

TEST(Navigator, AWrongLandmarkIsReinitialisedFromDetectionsThatAgreeWithOneAnother) {
  Scenario s;
  s.navigation.landmark_init_detections = 1;  // let the outlier in, as a single sighting would
  Bench b(s);
  ASSERT_EQ(b.Tick(b.Detection(Vec3(0.3, -0.3, 0.2))), UpdateResult::kInitialized);
  ASSERT_GT(b.LandmarkErrorM(), 0.4);
  const int needed = b.s.navigation.landmark_reinit_after_rejections;
  for (int i = 1; i < needed; ++i) EXPECT_EQ(b.Tick(b.Detection()), UpdateResult::kRejected);
  EXPECT_EQ(b.Tick(b.Detection()), UpdateResult::kReinitialized);
  EXPECT_LT(b.LandmarkErrorM(), 0.01);
  EXPECT_EQ(b.Tick(b.Detection()), UpdateResult::kAccepted);
}

TEST(Navigator, RejectedOutliersThatDisagreeWithOneAnotherNeverReinitialise) {
  Scenario s;
  s.navigation.detection_reacquire_after_rejections = 0;  // the gate alone, no forced update
  Bench b(s);
  for (int i = 0; i < 3; ++i) b.Tick(b.Detection());
  ASSERT_TRUE(b.nav.ekf().has_landmark(0));
  Rng rng(7, "outliers");
  for (int i = 0; i < 40; ++i) {
    const double a = rng.Uniform() * 2.0 * kPi;
    EXPECT_EQ(b.Tick(b.Detection(0.5 * Vec3(std::cos(a), std::sin(a), 0.2))),
              UpdateResult::kRejected);
  }
  EXPECT_LT(b.LandmarkErrorM(), 0.01);
}

}  // namespace
}  // namespace valvesim
