// Per-frame cost of the camera pipeline, split into render, noise/grey, ORB, matching,
// homography + PnP, and valve angles, at 640x480 and 320x240, on one thread (OpenCV and
// llvmpipe), for acquisition (no prior) and tracking (prior = last detection), over two scene
// sets: the approach (an orbit 1.0-1.8 m away, arm folded) and the intervention (hovering
// where the nominal grasp is reached, 0.75 m from the panel that fills the frame, swaying a
// few cm, the arm reaching in front of it), where a run spends most of its frames. Prints
// the per-stage mean CPU ms after Google Benchmark's own (wall and CPU) timing.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <ctime>
#include <filesystem>

#include "core/arm_ik.hpp"
#include "core/rng.hpp"
#include "vision/camera_pipeline.hpp"

namespace valvesim {
namespace {

// Process CPU time (all threads, llvmpipe's included): meaningful on a shared, loaded machine,
// where wall time also counts other processes' turns.
double Now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

Scenario BenchScenario(int width_px) {
  Scenario s;
  s.panel.template_image =
      (std::filesystem::path(VALVESIM_SOURCE_DIR) / "assets" / "panel_template.png").string();
  const double k = width_px / 640.0;
  s.camera.width_px = width_px;
  s.camera.height_px = static_cast<int>(480 * k);
  s.camera.fx_px *= k;
  s.camera.fy_px *= k;
  s.camera.cx_px = (s.camera.cx_px + 0.5) * k - 0.5;
  s.camera.cy_px = (s.camera.cy_px + 0.5) * k - 0.5;
  s.vision.opencv_threads = 1;
  s.vision.render_threads = 1;
  return s;
}

// A slow orbit 1.0-1.8 m in front of the panel, arm folded away: the approach phase.
std::vector<SceneState> Orbit(const Scenario& s, int n) {
  std::vector<SceneState> scenes;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double d = 1.0 + 0.8 * (0.5 + 0.5 * std::sin(2 * kPi * t));
    const double yaw = DegToRad(20.0) * std::sin(2 * kPi * t * 2);
    const Vec3 p_PC_P(d * std::sin(yaw), -0.05, -d * std::cos(yaw));
    const Vec3 z = (-p_PC_P).normalized();
    Mat3 R;
    R.col(2) = z;
    R.col(0) = Vec3::UnitY().cross(z).normalized();
    R.col(1) = z.cross(R.col(0));
    SceneState scene;
    scene.X_WB = s.panel.X_WP() * MakePose(R, p_PC_P) * s.camera.X_BC().inverse();
    scene.q_arm = ArmJoints(1.54, -0.1, 0.645, 0.0);
    scene.valve_angle_rad = {0.3, 1.2, 2.0, 2.8};
    scenes.push_back(scene);
  }
  return scenes;
}

// Hovering at the nominal grasp of valve 1, swaying +-3 cm and +-2 deg, the arm going from
// folded to the grasp and back.
std::vector<SceneState> Intervention(const Scenario& s, int n) {
  const int valve = 1;
  const Pose3 X_WB0 = NominalHoverX_WB(s.arm, s.panel, valve);
  const ArmJoints folded(1.54, -0.1, 0.645, 0.0);
  const ArmJoints grasp = NominalGraspJoints(0.0);
  std::vector<SceneState> scenes;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    const Vec3 sway(0.03 * std::sin(2 * kPi * t), 0.03 * std::sin(4 * kPi * t),
                    0.02 * std::cos(2 * kPi * t));
    const Mat3 yaw =
        Eigen::AngleAxisd(DegToRad(2.0) * std::sin(6 * kPi * t), Vec3::UnitZ()).toRotationMatrix();
    SceneState scene;
    scene.X_WB = MakePose(X_WB0.linear() * yaw, X_WB0.translation() + sway);
    const double reach = 0.5 - 0.5 * std::cos(2 * kPi * t);  // 0 -> 1 -> 0
    scene.q_arm = folded + reach * (grasp - folded);
    scene.valve_angle_rad = {0.3, 0.0, 2.0, 2.8};
    scenes.push_back(scene);
  }
  return scenes;
}

void Pipeline(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const bool tracking = state.range(1) != 0;
  const bool intervention = state.range(2) != 0;
  const Scenario s = BenchScenario(width);
  CameraPipeline pipe(s);
  pipe.SetClock(Now);
  const std::vector<SceneState> scenes = intervention ? Intervention(s, 100) : Orbit(s, 100);
  std::optional<Pose3> prior;
  std::size_t i = 0;
  int detected = 0, frames = 0;
  for (auto _ : state) {
    const auto d = pipe.Process(scenes[i++ % scenes.size()], tracking ? prior : std::nullopt);
    prior = d ? std::optional<Pose3>(d->X_CP) : std::nullopt;
    detected += d ? 1 : 0;
    ++frames;
  }
  const VisionTimings& t = pipe.timings();
  std::printf("\n%dx%d %s %s: detected %d/%d;", s.camera.width_px, s.camera.height_px,
              intervention ? "intervention" : "approach", tracking ? "tracking" : "acquisition",
              detected, frames);
  for (int k = 0; k < kNumVisionStages; ++k) {
    std::printf(" %s %.3f ms", VisionStageName(static_cast<VisionStage>(k)),
                1e3 * t.seconds[static_cast<std::size_t>(k)] / t.frames);
  }
  std::printf("; total %.3f ms/frame\n", 1e3 * t.total() / t.frames);
  state.counters["detected"] = static_cast<double>(detected) / frames;
}

BENCHMARK(Pipeline)
    ->ArgNames({"width", "tracking", "intervention"})
    ->ArgsProduct({{640, 320}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(200);

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
