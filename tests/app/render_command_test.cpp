// `valvesim render --at T`: the frame the camera of `valvesim run` took last before T, the
// same bytes as the frame `run` saves for that tick; and before any tick, the scene rendered.
#include <gtest/gtest.h>

#include <sstream>

#include "app/commands.hpp"
#include "app/vision_commands.hpp"
#include "scenarios/scenario_io.hpp"
#include "synthetic_demos.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using testing::ReadFile;
using testing::TempDir;

// Three seconds of the rendered loop, every camera frame saved, learning from two
// demonstrations written beside the scenario.
std::filesystem::path WriteRenderedScenario(const TempDir& dir) {
  return testing::WriteScenarioWithSyntheticDemos(
      dir.path(), "frames.json",
      R"({"name": "frames", "seed": 5, "sim": {"duration_s": 3.0},
          "output": {"save_frames_every": 1, "trajectory_csv": false}})",
      2, testing::SourceDir());
}

std::string Render(const std::filesystem::path& scenario, double at_s,
                   const std::filesystem::path& out) {
  RenderOptions o;
  o.scenario = scenario;
  o.out_file = out;
  o.at_s = at_s;
  o.annotate = true;
  std::ostringstream log;
  EXPECT_EQ(RenderCommand(o, log), 0);
  return ReadFile(out);
}

TEST(RenderCommand, TheFrameAtATimeIsTheOneRunSawThen) {
  TempDir dir;
  const auto scenario = WriteRenderedScenario(dir);
  RunOptions run;
  run.scenario = scenario;
  run.out_dir = dir / "run";
  run.progress = false;
  std::ostringstream sink;
  RunCommand(run, sink);
  // Camera ticks every 0.1 s from the first step: frame 20 is taken at t = 2.000 s and is the
  // last one before 2.05 s; frame 5 differs from it (the vehicle and arm have moved).
  const std::string saved_20 = ReadFile(dir / "run" / "frames" / "frame_000020_t2.000s.png");
  const std::string saved_5 = ReadFile(dir / "run" / "frames" / "frame_000005_t0.500s.png");
  ASSERT_FALSE(saved_20.empty());
  EXPECT_NE(saved_20, saved_5);
  EXPECT_EQ(Render(scenario, 2.05, dir / "at_2.05.png"), saved_20);
  EXPECT_EQ(Render(scenario, 0.55, dir / "at_0.55.png"), saved_5);
}

TEST(RenderCommand, BeforeTheFirstCameraTickRendersTheInitialScene) {
  TempDir dir;
  const auto scenario = WriteRenderedScenario(dir);
  const std::string at_0 = Render(scenario, 0.0, dir / "at_0.png");
  EXPECT_GT(at_0.size(), 10000u);  // a real picture, not an empty PNG
  EXPECT_EQ(Render(scenario, 0.0, dir / "again.png"), at_0);
}

}  // namespace
}  // namespace valvesim
