// Panel detection on rendered frames: accuracy over seeded random poses in the working range,
// no false detections without the panel, occlusion, noise, tracking, determinism.
#include "vision/panel_detector.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/camera_pipeline.hpp"
#include "vision/vision_test_support.hpp"

namespace valvesim {
namespace {

using namespace valvesim::testing;

class PanelDetectorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(VisionScenario());
    pipeline_ = new CameraPipeline(*scenario_);
  }
  static void TearDownTestSuite() {
    delete pipeline_;
    delete scenario_;
  }
  static Scenario* scenario_;
  static CameraPipeline* pipeline_;
};
Scenario* PanelDetectorTest::scenario_ = nullptr;
CameraPipeline* PanelDetectorTest::pipeline_ = nullptr;

struct Stats {
  std::vector<double> pos_m, rot_deg, valve_deg;
  int detected = 0, frames = 0, valves_known = 0, valves_total = 0;
};

void Accumulate(const Scenario& s, const std::optional<PanelDetection>& d, const Pose3& X_CP,
                const std::vector<double>& angles, Stats* st) {
  ++st->frames;
  if (!d) return;
  ++st->detected;
  st->pos_m.push_back(PositionError(d->X_CP, X_CP));
  st->rot_deg.push_back(OrientationErrorDeg(d->X_CP, X_CP));
  for (std::size_t k = 0; k < s.panel.valves.size(); ++k) {
    ++st->valves_total;
    if (!d->valve_angle_rad[k]) continue;
    ++st->valves_known;
    st->valve_deg.push_back(RadToDeg(HalfTurnDistance(*d->valve_angle_rad[k], angles[k])));
  }
}

void Print(const char* name, const Stats& st) {
  std::printf(
      "[ %s ] detected %d/%d; position error median %.2f mm max %.2f mm; orientation error "
      "median %.3f deg max %.3f deg; valve angles known %d/%d, error median %.2f deg max %.2f "
      "deg\n",
      name, st.detected, st.frames, 1e3 * Median(st.pos_m), 1e3 * Max(st.pos_m), Median(st.rot_deg),
      Max(st.rot_deg), st.valves_known, st.valves_total, Median(st.valve_deg), Max(st.valve_deg));
}

std::vector<double> RandomAngles(Rng& rng, std::size_t n) {
  std::vector<double> a(n);
  for (double& x : a) x = rng.Uniform(0.0, kPi);
  return a;
}

TEST_F(PanelDetectorTest, AccurateOverRandomPosesInTheWorkingRange) {
  const Scenario& s = *scenario_;
  Rng rng(42, "panel_detector_test");
  Stats st;
  for (int i = 0; i < 60; ++i) {
    const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.5, 35.0);
    const std::vector<double> angles = RandomAngles(rng, s.panel.valves.size());
    const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
    const auto d = pipeline_->Process(SceneForCamera(s, X_WC, angles), std::nullopt);
    Accumulate(s, d, X_CP, angles, &st);
  }
  Print("accuracy, acquisition", st);
  EXPECT_GE(st.detected, 57);
  EXPECT_LE(Median(st.pos_m), 0.01);
  EXPECT_LE(Max(st.pos_m), 0.04);
  EXPECT_LE(Median(st.rot_deg), 1.0);
  EXPECT_LE(Median(st.valve_deg), 2.0);
  // A reading is right or unknown: none wildly wrong (a dial's rim taken for the bar was 80-90
  // deg off before the estimator checked that no other direction shows a stronger bar).
  EXPECT_LE(Max(st.valve_deg), 15.0);
}

TEST_F(PanelDetectorTest, TrackingWithAPriorIsAsAccurate) {
  const Scenario& s = *scenario_;
  Rng rng(7, "panel_detector_tracking");
  Stats st;
  int tracked = 0;
  for (int i = 0; i < 30; ++i) {
    const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.5, 35.0);
    const std::vector<double> angles = RandomAngles(rng, s.panel.valves.size());
    const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
    // A prior off by what one camera period of motion gives: 2 cm and 1.5 deg.
    const Pose3 prior =
        MakePose(
            Eigen::AngleAxisd(DegToRad(1.5), Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix(),
            Vec3(0.02, -0.01, 0.01)) *
        X_CP;
    const auto d = pipeline_->Process(SceneForCamera(s, X_WC, angles), prior);
    tracked += pipeline_->diagnostics().tracked ? 1 : 0;
    Accumulate(s, d, X_CP, angles, &st);
  }
  Print("accuracy, tracking", st);
  std::printf("[ tracking ] %d/30 frames solved by the guided search\n", tracked);
  EXPECT_GE(st.detected, 29);
  EXPECT_GE(tracked, 25);
  EXPECT_LE(Median(st.pos_m), 0.01);
  EXPECT_LE(Max(st.pos_m), 0.04);
  EXPECT_LE(Median(st.rot_deg), 1.0);
  EXPECT_LE(Max(st.valve_deg), 15.0);
}

TEST_F(PanelDetectorTest, NoDetectionWithoutThePanel) {
  const Scenario& s = *scenario_;
  Rng rng(11, "panel_detector_empty");
  int false_detections = 0, frames = 0;
  for (int i = 0; i < 30; ++i) {
    // Turned away from the panel (yaw 70..290 deg), or pitched down at the seabed.
    const double yaw = DegToRad(rng.Uniform(70.0, 290.0));
    const double pitch = (i % 3 == 0) ? DegToRad(rng.Uniform(-60.0, -30.0)) : 0.0;
    SceneState scene;
    scene.X_WB = MakePose(RotationFromRpy(0.0, pitch, yaw),
                          s.panel.position_W_m + Vec3(rng.Uniform(-2.0, -0.8), rng.Uniform(-1, 1),
                                                      rng.Uniform(-1.0, 1.0)));
    scene.q_arm = (i % 2) ? ArmJoints(0.0, 1.25, -0.3, 0.0) : ArmOutOfView();
    const Pose3 X_CP = (scene.X_WB * s.camera.X_BC()).inverse() * s.panel.X_WP();
    if (PanelInView(s, X_CP, -200.0)) continue;  // not even partly in view
    // With and without a (wrong) prior: tracking must not invent the panel either.
    const std::optional<Pose3> prior =
        (i % 4 == 1) ? std::optional<Pose3>(MakePose(Mat3::Identity(), Vec3(0, 0, 1.5)))
                     : std::nullopt;
    ++frames;
    if (pipeline_->Process(scene, prior)) ++false_detections;
  }
  std::printf("[ no panel ] %d false detections in %d frames\n", false_detections, frames);
  EXPECT_GE(frames, 20);
  EXPECT_EQ(false_detections, 0);
}

TEST_F(PanelDetectorTest, HeavyOcclusionGivesACorrectPoseOrNothing) {
  const Scenario& s = *scenario_;
  const cv::Mat tpl = cv::imread(s.panel.template_image);
  VisionPipeline vision(s.camera, s.panel, s.vision, tpl);
  Rng rng(5, "panel_detector_occlusion");
  int detected = 0, wrong = 0, frames = 0;
  for (int i = 0; i < 20; ++i) {
    const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.0, 30.0);
    const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
    cv::Mat frame = pipeline_->Process(SceneForCamera(s, X_WC, {}), std::nullopt)
                        ? pipeline_->frame().clone()
                        : pipeline_->frame().clone();
    // Cover 70-90 % of the panel's image with a dark slab (a passing body, the arm).
    const std::vector<cv::Point2d> c = vision.detector().ProjectFaceCorners(X_CP);
    std::vector<cv::Point2f> cf(c.begin(), c.end());
    const cv::Rect box = cv::boundingRect(cf);
    const double f = rng.Uniform(0.7, 0.9);
    cv::Rect cover = box;
    if (i % 2) {
      cover.width = static_cast<int>(box.width * f);
    } else {
      cover.height = static_cast<int>(box.height * f);
      cover.y += box.height - cover.height;
    }
    cv::rectangle(frame, cover, cv::Scalar(30, 35, 40), cv::FILLED);
    ++frames;
    const auto d = vision.Analyze(frame, std::nullopt);
    if (!d) continue;
    ++detected;
    if (PositionError(d->X_CP, X_CP) > 0.04 || OrientationErrorDeg(d->X_CP, X_CP) > 3.0) ++wrong;
  }
  std::printf("[ occlusion 70-90 %% ] detected %d/%d, wrong poses %d\n", detected, frames, wrong);
  EXPECT_EQ(wrong, 0);
}

TEST_F(PanelDetectorTest, RobustToNoiseBlurAndTheArmInFront) {
  Scenario s = *scenario_;
  s.camera.image_noise_std = 6.0;
  s.camera.blur_sigma_px = 0.8;
  CameraPipeline noisy(s);
  Rng rng(9, "panel_detector_noise");
  Stats st;
  for (int i = 0; i < 30; ++i) {
    const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.0, 30.0);
    const std::vector<double> angles = RandomAngles(rng, s.panel.valves.size());
    SceneState scene = SceneForCamera(s, X_WC, angles);
    // The arm partly in front: raised, swung by a random slew.
    scene.q_arm = ArmJoints(rng.Uniform(-0.4, 0.6), rng.Uniform(0.9, 1.4), -0.3, 0.0);
    const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
    Accumulate(s, noisy.Process(scene, std::nullopt), X_CP, angles, &st);
  }
  Print("noise 6 + blur 0.8 px + arm in front", st);
  EXPECT_GE(st.detected, 24);
  EXPECT_LE(Median(st.pos_m), 0.02);
  EXPECT_LE(Max(st.pos_m), 0.06);
  EXPECT_LE(Max(st.valve_deg), 15.0);
}

TEST_F(PanelDetectorTest, SameFrameSameDetection) {
  Scenario s = *scenario_;
  s.camera.image_noise_std = 4.0;
  Rng rng(13, "panel_detector_determinism");
  const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.5, 35.0);
  const SceneState scene = SceneForCamera(s, X_WC, {0.2, 0.9, 1.7, 2.9});
  CameraPipeline a(s), b(s);
  const auto da = a.Process(scene, std::nullopt);
  const auto db = b.Process(scene, std::nullopt);
  ASSERT_TRUE(da && db);
  EXPECT_EQ(cv::norm(a.frame(), b.frame(), cv::NORM_INF), 0.0);
  EXPECT_TRUE(da->X_CP.matrix() == db->X_CP.matrix());
  EXPECT_TRUE(da->cov_CP == db->cov_CP);
  EXPECT_EQ(da->inliers, db->inliers);
  EXPECT_EQ(da->valve_angle_rad, db->valve_angle_rad);
  // The next frame gets fresh noise, identically in both.
  a.Process(scene, std::nullopt);
  b.Process(scene, std::nullopt);
  EXPECT_EQ(cv::norm(a.frame(), b.frame(), cv::NORM_INF), 0.0);
}

// Drawing only the region tracking reads gives the detections a whole frame gives, bit for
// bit: the region's pixels are the full render's, and a failed track draws the frame again.
TEST_F(PanelDetectorTest, RenderingOnlyTheTrackedRegionChangesNoDetection) {
  const Scenario& s = *scenario_;
  Rng rng(17, "panel_detector_regions");
  CameraPipeline whole(s), regions(s);
  regions.RenderOnlyWhatVisionReads(true);
  int frames = 0, detected = 0;
  for (int i = 0; i < 24; ++i) {
    const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.5, 35.0);
    const SceneState scene = SceneForCamera(s, X_WC, RandomAngles(rng, s.panel.valves.size()));
    const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
    // Priors from good (1 cm) to lost (0.4 m off: tracking fails, the fallback searches).
    const double off_m = i % 4 == 3 ? 0.4 : 0.01;
    const Pose3 prior = MakePose(Mat3::Identity(), Vec3(off_m, -off_m, 0.0)) * X_CP;
    const auto a = whole.Process(scene, prior);
    const auto b = regions.Process(scene, prior);
    ++frames;
    ASSERT_EQ(a.has_value(), b.has_value()) << "frame " << i;
    EXPECT_EQ(whole.diagnostics().tracked, regions.diagnostics().tracked) << "frame " << i;
    if (!a) continue;
    ++detected;
    EXPECT_TRUE(a->X_CP.matrix() == b->X_CP.matrix()) << "frame " << i;
    EXPECT_TRUE(a->cov_CP == b->cov_CP) << "frame " << i;
    EXPECT_EQ(a->inliers, b->inliers) << "frame " << i;
    EXPECT_EQ(a->valve_angle_rad, b->valve_angle_rad) << "frame " << i;
  }
  EXPECT_GE(detected, 20);
  // Most frames were drawn in their region only; the lost priors' were drawn twice.
  EXPECT_GE(regions.timings().region_renders, 12);
  EXPECT_LT(regions.timings().region_renders, frames);
  EXPECT_EQ(whole.timings().region_renders, 0);
}

// Measuring only the task's valve (the loop's setting when no frame is kept) gives that
// valve's angle exactly as measuring all does, and leaves the others unknown.
TEST_F(PanelDetectorTest, MeasuringOnlyOneValveGivesItsAngleAsMeasuringAll) {
  const Scenario& s = *scenario_;
  Rng rng(23, "panel_detector_one_valve");
  CameraPipeline all(s), one(s);
  const int k = 2;
  one.MeasureOnlyValve(k);
  int measured = 0;
  for (int i = 0; i < 16; ++i) {
    const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.0, 25.0);
    const SceneState scene = SceneForCamera(s, X_WC, RandomAngles(rng, s.panel.valves.size()));
    const auto a = all.Process(scene, std::nullopt);
    const auto b = one.Process(scene, std::nullopt);
    ASSERT_EQ(a.has_value(), b.has_value()) << "frame " << i;
    if (!a) continue;
    ASSERT_EQ(b->valve_angle_rad.size(), s.panel.valves.size());
    EXPECT_EQ(a->valve_angle_rad[k], b->valve_angle_rad[k]) << "frame " << i;
    for (std::size_t j = 0; j < s.panel.valves.size(); ++j) {
      if (static_cast<int>(j) != k) {
        EXPECT_FALSE(b->valve_angle_rad[j]) << "frame " << i;
      }
    }
    measured += a->valve_angle_rad[k] ? 1 : 0;
  }
  EXPECT_GE(measured, 5);  // the others: the handle outside the image, or too few edge pixels
}

TEST_F(PanelDetectorTest, CovarianceIsConsistentWithTheErrors) {
  // Normalised estimation error squared over the random poses: with a consistent covariance
  // its mean is about 6 (the dimension); far above means overconfident.
  const Scenario& s = *scenario_;
  Rng rng(42, "panel_detector_test");
  std::vector<double> nees;
  for (int i = 0; i < 30; ++i) {
    const Pose3 X_WC = RandomCameraPose(s, rng, 0.8, 2.5, 35.0);
    RandomAngles(rng, s.panel.valves.size());
    const Pose3 X_CP = X_WC.inverse() * s.panel.X_WP();
    const auto d = pipeline_->Process(SceneForCamera(s, X_WC, {}), std::nullopt);
    if (!d) continue;
    Vec6 e;
    e.head<3>() = X_CP.translation() - d->X_CP.translation();
    const Eigen::AngleAxisd aa(X_CP.linear() * d->X_CP.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
    nees.push_back(e.dot(d->cov_CP.ldlt().solve(e)));
  }
  double mean = 0.0;
  for (double v : nees) mean += v / nees.size();
  std::printf("[ covariance ] NEES mean %.2f median %.2f over %zu frames (6 = consistent)\n", mean,
              Median(nees), nees.size());
  EXPECT_LT(Median(nees), 30.0);
}

}  // namespace
}  // namespace valvesim
