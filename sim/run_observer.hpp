#pragma once
// What a run reports while it goes: trajectory rows at the log rate and events as they happen.
// The app turns these into trajectory.csv and events.jsonl; tests record them. sim/ knows no
// file format.
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace valvesim {

using EventValue = std::variant<bool, std::int64_t, double, std::string>;

struct Event {
  double t_s = 0.0;
  std::string type;  // e.g. "perturbation_start", "detection_lost", "grasp"
  std::vector<std::pair<std::string, EventValue>> data;
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// Column names (with units) of every row that follows; called once before the first row.
  virtual void OnColumns(const std::vector<std::string>& columns) = 0;
  virtual void OnRow(std::span<const double> row) = 0;
  virtual void OnEvent(const Event& event) = 0;
};

enum class Stage : int;

/// Told of every stage the loop runs, in order, before it runs (profilers, tests).
class StageListener {
 public:
  virtual ~StageListener() = default;
  virtual void OnStage(Stage stage, std::int64_t step) = 0;
};

/// A wall clock, injected by the app to measure per-stage cost for timing.json. The simulation
/// never reads it for anything that affects results.
class WallClock {
 public:
  virtual ~WallClock() = default;
  virtual double Seconds() = 0;
};

}  // namespace valvesim
