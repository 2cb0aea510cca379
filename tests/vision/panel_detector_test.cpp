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
}

}  // namespace
}  // namespace valvesim
