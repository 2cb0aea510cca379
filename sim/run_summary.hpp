#pragma once
// The metrics of one run (docs/architecture.md, "Metrics contract"). A value stays empty ("not
// run", written as null) until the capability that fills it exists in the run.
#include <cstdint>
#include <optional>
#include <string>

namespace valvesim {

struct RunSummary {
  bool success = false;
  std::string outcome = "not_run";  // turned, grasp_failed, timeout, lost_valve, collision, ...
  std::string reason;               // one human-readable sentence on the outcome
  double sim_time_s = 0.0;
  std::int64_t physics_steps = 0;
  std::int64_t camera_frames = 0;
  std::int64_t detections = 0;
  std::optional<double> time_to_grasp_s;
  std::optional<double> grasp_position_error_m;
  std::optional<double> grasp_orientation_error_deg;
  std::optional<double> valve_turned_deg;
  std::optional<double> rms_to_demo_mean_m;
  std::optional<double> nav_position_rms_m;
  // Model-aided navigation: when the filter stopped trusting the model (its DVL innovations
  // inconsistent with it) and fell back to constant velocity, s; empty if it never did.
  std::optional<double> nav_model_fault_s;
  std::optional<double> detection_rate;
  std::optional<std::int64_t> ik_fallbacks;
  std::optional<double> max_contact_impulse_Ns;
  std::optional<double> vehicle_excursion_m;
  // Least true clearance of the arm's joints and the hull to the panel face over the run
  // (core/keep_out.hpp), m.
  std::optional<double> min_face_clearance_m;
  std::uint64_t seed = 0;
};

}  // namespace valvesim
