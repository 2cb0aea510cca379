// End-to-end tests of `valvesim run` through RunCommand: the output files, their
// byte-reproducibility, and that a failed run publishes nothing and keeps earlier results.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "app/commands.hpp"
#include "scenarios/scenario_io.hpp"
#include "synthetic_demos.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::TempDir;

const char* kShortScenario = R"({
  "name": "short", "seed": 3,
  "sim": {"duration_s": 2.0},
  "camera": {"mode": "model"},
  "vehicle": {"net_buoyancy_N": 2.0, "initial_rpy_deg": [5, -3, 10]}
})";

// A two-second scenario learning from demonstration files written beside it.
std::filesystem::path WriteShortScenario(const TempDir& dir) {
  return testing::WriteScenarioWithSyntheticDemos(dir.path(), "short.json", kShortScenario, 2,
                                                  testing::SourceDir());
}

int RunScenario(const std::filesystem::path& scenario, const std::filesystem::path& out,
                std::vector<std::string> overrides = {}) {
  RunOptions o;
  o.scenario = scenario;
  o.out_dir = out;
  o.overrides = std::move(overrides);
  o.progress = false;
  std::ostringstream sink;
  return RunCommand(o, sink);
}

TEST(RunCommand, WritesEveryOutput) {
  TempDir dir;
  const auto scenario = WriteShortScenario(dir);
  RunScenario(scenario, dir / "out");
  for (const char* name : {"scenario.resolved.json", "metrics.json", "trajectory.csv",
                           "events.jsonl", "timing.json", "model.json"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "out" / name)) << name;
  }
  const std::string csv = ReadFile(dir / "out" / "trajectory.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("t_s,", 0), 0u) << header;
  EXPECT_THAT(header, HasSubstr("x_WB_m,y_WB_m,z_WB_m"));
  EXPECT_THAT(header, HasSubstr("x_VE_V_des_m"));
  const Json metrics = Json::parse(ReadFile(dir / "out" / "metrics.json"));
  for (const char* key :
       {"success", "outcome", "sim_time_s", "time_to_grasp_s", "grasp_position_error_m",
        "grasp_orientation_error_deg", "valve_turned_deg", "rms_to_demo_mean_m",
        "nav_position_rms_m", "detection_rate", "ik_fallbacks", "max_contact_impulse_Ns",
        "vehicle_excursion_m", "seed"}) {
    EXPECT_TRUE(metrics.contains(key)) << key;
  }
  EXPECT_EQ(metrics["seed"], 3);
  EXPECT_DOUBLE_EQ(metrics["sim_time_s"].get<double>(), 2.0);
  const Json timing = Json::parse(ReadFile(dir / "out" / "timing.json"));
  EXPECT_GT(timing["real_time_factor"].get<double>(), 0.0);
  EXPECT_TRUE(timing["stages"].contains("physics"));
}

TEST(RunCommand, TwoRunsAreByteIdenticalExceptTiming) {
  TempDir dir;
  const auto scenario = WriteShortScenario(dir);
  RunScenario(scenario, dir / "a");
  RunScenario(scenario, dir / "b");
  for (const char* name :
       {"scenario.resolved.json", "metrics.json", "trajectory.csv", "events.jsonl", "model.json"}) {
    const std::string a = ReadFile(dir / "a" / name);
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, ReadFile(dir / "b" / name)) << name << " differs between two identical runs";
  }
}

TEST(RunCommand, TheSeedChangesTheResolvedScenarioAndIsRecorded) {
  TempDir dir;
  const auto scenario = WriteShortScenario(dir);
  RunOptions o;
  o.scenario = scenario;
  o.out_dir = dir / "s";
  o.seed = 99;
  o.progress = false;
  std::ostringstream sink;
  RunCommand(o, sink);
  EXPECT_EQ(Json::parse(ReadFile(dir / "s" / "metrics.json"))["seed"], 99);
  EXPECT_EQ(Json::parse(ReadFile(dir / "s" / "scenario.resolved.json"))["seed"], 99);
}

TEST(RunCommand, BadInputThrowsAndLeavesEarlierResultsUntouched) {
  TempDir dir;
  const auto good = WriteShortScenario(dir);
  RunScenario(good, dir / "out");
  const std::string before = ReadFile(dir / "out" / "trajectory.csv");
  const auto bad = dir.Write("bad.json", R"({"sim": {"duration_s": -1}})");
  EXPECT_THROW(RunScenario(bad, dir / "out"), ScenarioError);
  EXPECT_THROW(RunScenario(good, dir / "out", {"vehicle/nope=1"}), ScenarioError);
  EXPECT_EQ(ReadFile(dir / "out" / "trajectory.csv"), before);
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir / "out")) ++files;
  EXPECT_EQ(files, 6u) << "a temporary was left behind";
}

TEST(RunCommand, ResolvedScenarioRunsToTheSameResult) {
  TempDir dir;
  const auto scenario = WriteShortScenario(dir);
  RunScenario(scenario, dir / "first");
  RunScenario(dir / "first" / "scenario.resolved.json", dir / "second");
  EXPECT_EQ(ReadFile(dir / "first" / "trajectory.csv"),
            ReadFile(dir / "second" / "trajectory.csv"));
}

}  // namespace
}  // namespace valvesim
