// Cost of the navigation filter (docs/architecture.md, "Costs": EKF predict + landmark update ~1-2
// us): prediction, each update with the panel landmark in the state, the valve estimate, and one
// second of the navigation stage (sensors + detection model + navigator) at the default rates.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/navigator.hpp"
#include "sim/detection_model.hpp"
#include "sim/sensors.hpp"

namespace valvesim {
namespace {

Scenario BenchScenario() {
  Scenario s;
  s.camera.mode = "model";
  s.panel.position_W_m = Vec3(1.45, 0.0, 5.55);
  s.panel.heading_deg = 0.0;
  return s;
}

const Pose3 kX_WB = MakePose(Mat3::Identity(), Vec3(0.0, 0.0, 5.0));

// A filter with the panel landmark, fed with exact measurements.
struct Filter {
  Scenario s = BenchScenario();
  DetectionModel dm{s};
  EkfSlam ekf{s.navigation, s.sensors, s.camera.X_BC()};
  PanelDetection detection;
  double t = 0.0;
  Filter() {
    ekf.Initialize(0.0, kX_WB.translation(), Vec3::Zero());
    detection.X_CP = dm.TrueX_CP(kX_WB);
    ekf.UpdatePanel(detection, Mat3::Identity());
  }
};

void BM_EkfPredict(benchmark::State& state) {
  Filter f;
  for (auto _ : state) {
    f.ekf.Predict(f.t += 0.01);
    benchmark::DoNotOptimize(f.ekf.covariance().data());
  }
}
BENCHMARK(BM_EkfPredict);

void BM_EkfPredictAndDvlUpdate(benchmark::State& state) {
  Filter f;
  for (auto _ : state) {
    f.ekf.Predict(f.t += 0.2);
    benchmark::DoNotOptimize(f.ekf.UpdateDvl(Vec3::Zero(), Mat3::Identity()));
  }
}
BENCHMARK(BM_EkfPredictAndDvlUpdate);

void BM_EkfPredictAndDepthUpdate(benchmark::State& state) {
  Filter f;
  for (auto _ : state) {
    f.ekf.Predict(f.t += 0.1);
    benchmark::DoNotOptimize(f.ekf.UpdateDepth(5.0));
  }
}
BENCHMARK(BM_EkfPredictAndDepthUpdate);

void BM_EkfPredictAndPanelUpdate(benchmark::State& state) {
  Filter f;
  for (auto _ : state) {
    f.ekf.Predict(f.t += 0.1);
    benchmark::DoNotOptimize(f.ekf.UpdatePanel(f.detection, Mat3::Identity()));
  }
}
BENCHMARK(BM_EkfPredictAndPanelUpdate);

void BM_ValveEstimate(benchmark::State& state) {
  Filter f;
  const LandmarkEstimate panel = *f.ekf.landmark(0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(ComposeValveEstimate(panel, f.s.panel, 1, 0.0, 1e-3).cov.data());
  }
}
BENCHMARK(BM_ValveEstimate);

// One simulated second of stages 4-6 without physics: 1000 steps of sensor sampling and
// navigation, 10 camera ticks of the detection model.
void BM_NavigationStageOneSecond(benchmark::State& state) {
  const Scenario s = BenchScenario();
  Sensors sensors(s);
  DetectionModel dm(s);
  Navigator nav(s);
  nav.Start(0.0, kX_WB.translation(), Vec3::Zero());
  SensorReadings readings;
  PanelDetection detection;
  const std::vector<double> angles(s.panel.valves.size(), 0.0);
  std::int64_t step = 0;
  VehicleState truth;
  truth.X_WB = kX_WB;
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i, ++step) {
      sensors.Sample(step, truth, &readings);
      nav.OnSensors(readings);
      if (step % 100 == 0) {
        const bool seen = dm.Detect(truth.X_WB, angles, &detection);
        nav.OnCamera(static_cast<double>(step) * 1e-3, seen ? &detection : nullptr);
      }
    }
    benchmark::DoNotOptimize(nav.estimate().p_WB_W.data());
  }
}
BENCHMARK(BM_NavigationStageOneSecond)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
