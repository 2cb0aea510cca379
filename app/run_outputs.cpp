#include "app/run_outputs.hpp"

#include <charconv>
#include <cmath>

namespace valvesim {

using OJson = nlohmann::ordered_json;

std::string FormatDouble(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  const auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

RunRecorder::RunRecorder(const std::filesystem::path& out_dir, bool write_trajectory)
    : events_(out_dir / "events.jsonl") {
  if (write_trajectory) trajectory_ = std::make_unique<AtomicFile>(out_dir / "trajectory.csv");
}

void RunRecorder::OnColumns(const std::vector<std::string>& columns) {
  if (!trajectory_) return;
  std::string header;
  for (const auto& c : columns) header += (header.empty() ? "" : ",") + c;
  trajectory_->stream() << header << '\n';
}

void RunRecorder::OnRow(std::span<const double> row) {
  if (!trajectory_) return;
  line_.clear();
  char buf[32];
  for (std::size_t i = 0; i < row.size(); ++i) {
    if (i) line_.push_back(',');
    if (std::isfinite(row[i])) {
      const auto r = std::to_chars(buf, buf + sizeof(buf), row[i]);
      line_.append(buf, r.ptr);
    } else {
      line_.append(FormatDouble(row[i]));
    }
  }
  line_.push_back('\n');
  trajectory_->stream().write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

void RunRecorder::OnEvent(const Event& event) {
  OJson j;
  j["t_s"] = event.t_s;
  j["type"] = event.type;
  for (const auto& [key, value] : event.data) {
    std::visit([&, &k = key](const auto& v) { j[k] = v; }, value);
  }
  events_.stream() << j.dump() << '\n';
}

void RunRecorder::Commit() {
  if (trajectory_) trajectory_->Commit();
  events_.Commit();
}

namespace {
template <class T>
OJson Optional(const std::optional<T>& v) {
  return v ? OJson(*v) : OJson(nullptr);
}
}  // namespace

OJson SummaryToJson(const RunSummary& s) {
  OJson j;
  j["success"] = s.success;
  j["outcome"] = s.outcome;
  j["reason"] = s.reason;
  j["sim_time_s"] = s.sim_time_s;
  j["time_to_grasp_s"] = Optional(s.time_to_grasp_s);
  j["grasp_position_error_m"] = Optional(s.grasp_position_error_m);
  j["grasp_orientation_error_deg"] = Optional(s.grasp_orientation_error_deg);
  j["valve_turned_deg"] = Optional(s.valve_turned_deg);
  j["rms_to_demo_mean_m"] = Optional(s.rms_to_demo_mean_m);
  j["nav_position_rms_m"] = Optional(s.nav_position_rms_m);
  j["nav_model_fault_s"] = Optional(s.nav_model_fault_s);
  j["detection_rate"] = Optional(s.detection_rate);
  j["ik_fallbacks"] = Optional(s.ik_fallbacks);
  j["max_contact_impulse_Ns"] = Optional(s.max_contact_impulse_Ns);
  j["vehicle_excursion_m"] = Optional(s.vehicle_excursion_m);
  j["min_face_clearance_m"] = Optional(s.min_face_clearance_m);
  j["physics_steps"] = s.physics_steps;
  j["camera_frames"] = s.camera_frames;
  j["detections"] = s.detections;
  j["seed"] = s.seed;
  return j;
}

OJson TimingToJson(const TimingReport& t) {
  OJson j;
  j["wall_s"] = t.wall_s;
  j["sim_s"] = t.sim_s;
  // Of the reproduction episode's loop (learning and setup excluded): what a sweep pays per
  // simulated second.
  j["real_time_factor"] = t.loop_s > 0 ? t.sim_s / t.loop_s : 0.0;
  j["setup_s"] = t.setup_s;
  j["learning_s"] = t.learning_s;
  j["loop_s"] = t.loop_s;
  OJson stages = OJson::object();
  for (int i = 0; i < kNumStages; ++i) {
    stages[StageName(static_cast<Stage>(i))] = t.stage_seconds[static_cast<std::size_t>(i)];
  }
  j["stages"] = stages;
  return j;
}

}  // namespace valvesim
