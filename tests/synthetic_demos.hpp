#pragma once
// Demonstrations a user might bring: smooth approaches of E from where it starts in a scenario
// to a pre-grasp point in front of the cross-bar and in to the grasp pose, each bending a
// little differently. Written as real demonstration CSV files and learned by the real learner.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/arm_kinematics.hpp"
#include "core/demonstration.hpp"
#include "core/scenario.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/scenario_io.hpp"

namespace valvesim::testing {

/// X_VE at t = 0 of a scenario (true initial vehicle pose and joints).
inline Pose3 InitialX_VE(const Scenario& s) {
  const Pose3 X_WB = MakePose(RotationFromRpy(DegToRad(s.vehicle.initial_rpy_deg.x()),
                                              DegToRad(s.vehicle.initial_rpy_deg.y()),
                                              DegToRad(s.vehicle.initial_rpy_deg.z())),
                              s.vehicle.initial_position_W_m);
  const ValveParams& v = s.panel.valves[static_cast<std::size_t>(s.task.valve_index)];
  const Pose3 X_WV =
      s.panel.X_WP() * s.panel.X_PV(s.task.valve_index, DegToRad(v.initial_angle_deg));
  return X_WV.inverse() * X_WB * X_BE(s.arm, InitialJoints(s.arm));
}

inline double SmoothStep(double a) { return a * a * (3.0 - 2.0 * a); }

/// Demonstration k of n: start -> pre-grasp (standoff_m in front, along -z_V) -> grasp.
inline Demonstration SyntheticDemo(const Pose3& X_VE0, int k, int n, double duration_s,
                                   double standoff_m = 0.05) {
  Demonstration d;
  const Vec3 p0 = X_VE0.translation();
  const Vec3 rpy0 = RpyFromRotation(X_VE0.linear());
  const Vec3 pre(0.0, 0.0, -standoff_m);
  const double bend = 0.03 * (k - 0.5 * (n - 1));
  const int samples = 400;
  for (int i = 0; i <= samples; ++i) {
    const double s = static_cast<double>(i) / samples;
    Vec3 p;
    Vec3 rpy;
    if (s < 0.7) {
      const double a = SmoothStep(s / 0.7);
      p = p0 + (pre - p0) * a;
      p.y() += bend * std::sin(kPi * a);
      rpy = rpy0 * (1.0 - a);
    } else {
      const double a = SmoothStep((s - 0.7) / 0.3);
      p = pre * (1.0 - a);
      rpy = Vec3::Zero();
    }
    d.t_s.push_back(s * duration_s);
    d.p_VE_V_m.push_back(p);
    d.rpy_VE_rad.push_back(rpy);
  }
  d.source = "synthetic " + std::to_string(k);
  return d;
}

/// Writes n synthetic demonstrations into dir; returns their paths.
inline std::vector<std::string> WriteSyntheticDemos(const Scenario& s,
                                                    const std::filesystem::path& dir, int n = 4) {
  std::vector<std::string> files;
  const Pose3 X_VE0 = InitialX_VE(s);
  for (int k = 0; k < n; ++k) {
    const auto path = dir / ("demo_" + std::to_string(k) + ".csv");
    WriteDemonstrationCsv(path, SyntheticDemo(X_VE0, k, n, 20.0 + 1.5 * k));
    files.push_back(path.string());
  }
  return files;
}

/// Writes dir/name: the scenario `base_json` learning from n synthetic demonstrations written
/// beside it (from that scenario's own start; data_dir as in LoadOptions). Returns its path.
inline std::filesystem::path WriteScenarioWithSyntheticDemos(
    const std::filesystem::path& dir, const std::string& name, const std::string& base_json, int n,
    const std::filesystem::path& data_dir) {
  LoadOptions load;
  load.data_dir = data_dir;
  Json j = Json::parse(base_json);
  j["demonstrations"]["files"] = WriteSyntheticDemos(LoadScenarioJson(j, name, dir, load), dir, n);
  const auto path = dir / name;
  std::ofstream(path, std::ios::binary) << j.dump();
  return path;
}

}  // namespace valvesim::testing
