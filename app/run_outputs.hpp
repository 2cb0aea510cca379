#pragma once
// The files of one run (docs/architecture.md, "Outputs"): trajectory.csv and events.jsonl are
// streamed while the run goes, metrics.json, scenario.resolved.json and timing.json written at the
// end. Every file is atomic (app/atomic_file.hpp); all but timing.json are byte-reproducible.
#include <array>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/atomic_file.hpp"
#include "sim/run_observer.hpp"
#include "sim/run_summary.hpp"
#include "sim/schedule.hpp"

namespace valvesim {

/// Shortest text that reads back to the same double ("0.1", "1e-05", "-3"); "nan"/"inf" as is.
std::string FormatDouble(double v);

/// Streams trajectory.csv (optional) and events.jsonl into temporaries; Commit() publishes them.
class RunRecorder final : public RunObserver {
 public:
  RunRecorder(const std::filesystem::path& out_dir, bool write_trajectory);
  void OnColumns(const std::vector<std::string>& columns) override;
  void OnRow(std::span<const double> row) override;
  void OnEvent(const Event& event) override;
  void Commit();

 private:
  std::unique_ptr<AtomicFile> trajectory_;
  AtomicFile events_;
  std::string line_;  // reused row buffer
};

nlohmann::ordered_json SummaryToJson(const RunSummary& summary);

struct TimingReport {
  double wall_s = 0.0;
  double sim_s = 0.0;
  std::array<double, kNumStages> stage_seconds{};
  double setup_s = 0.0;     // building the world and the perception
  double learning_s = 0.0;  // recording demonstrations and learning the DMP
  double loop_s = 0.0;      // the reproduction episode's loop
};
nlohmann::ordered_json TimingToJson(const TimingReport& timing);

}  // namespace valvesim
