// The rendered camera as the loop's perception: a frame without the panel says which vision
// check failed, and a run whose vehicle is pushed until the panel leaves the view writes that
// reason with its detection_lost event in events.jsonl.
#include "app/rendered_perception.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "app/commands.hpp"
#include "scenarios/json_archive.hpp"
#include "scenarios/scenario_io.hpp"
#include "synthetic_demos.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;
using testing::TempDir;

TEST(RenderedPerception, AFrameWithoutThePanelSaysWhichCheckFailed) {
  LoadOptions load;
  load.data_dir = testing::SourceDir();
  const Scenario s = LoadScenarioJson(Json::object(), "defaults", testing::SourceDir(), load);
  RenderedPerception camera(s);
  SceneState scene;
  // Facing away from the panel, at the seabed's depth range: open water.
  scene.X_WB = MakePose(RotationFromRpy(0.0, 0.0, kPi), s.panel.position_W_m - Vec3(1.5, 0, 0));
  scene.q_arm = ArmJoints(1.54, -0.1, 0.645, 0.0);
  scene.valve_angle_rad.assign(s.panel.valves.size(), 0.0);
  PanelDetection d;
  EXPECT_FALSE(camera.Observe(scene, std::nullopt, &d));
  EXPECT_THAT(camera.MissReason(), MatchesRegex("too few (matches|homography inliers): [0-9]+ < "
                                                "25 \\(vision.min_inliers\\)"));
}

TEST(RenderedPerception, ALostDetectionInEventsSaysWhy) {
  TempDir dir;
  // Pushed east (sideways) hard from t = 1 s: the panel slides out of the camera's view.
  const auto scenario = testing::WriteScenarioWithSyntheticDemos(
      dir.path(), "pushed.json",
      R"({"name": "pushed", "seed": 4, "sim": {"duration_s": 5.0},
          "output": {"trajectory_csv": false},
          "perturbations": [{"type": "force", "start_s": 1.0, "duration_s": 4.0,
                             "force_N": [0, 600, 0], "frame": "world"}]})",
      2, testing::SourceDir());
  RunOptions run;
  run.scenario = scenario;
  run.out_dir = dir / "run";
  run.progress = false;
  std::ostringstream sink;
  RunCommand(run, sink);
  std::ifstream events(dir / "run" / "events.jsonl");
  std::string line, lost;
  while (std::getline(events, line)) {
    if (line.find("\"detection_lost\"") != std::string::npos) lost = line;
  }
  ASSERT_FALSE(lost.empty()) << "the panel was never lost";
  const Json event = Json::parse(lost);
  ASSERT_TRUE(event.contains("reason")) << lost;
  // A vision check, named with its parameter, measured value and threshold.
  EXPECT_THAT(event.at("reason").get<std::string>(), HasSubstr("(vision."));
}

}  // namespace
}  // namespace valvesim
