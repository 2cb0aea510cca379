// Where a run's model comes from (app/episodes.cpp, ObtainModel): reproducing a saved model
// (`run --model`, dmp.model) gives the same bytes as learning it again from the same
// demonstrations; a saved model that is broken or fails its checks is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "app/commands.hpp"
#include "app/learn_command.hpp"
#include "scenarios/dmp_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "synthetic_demos.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::TempDir;

// Long enough for the reach to play out and the grasp to start.
const char* kScenario = R"({
  "name": "reach", "seed": 5,
  "sim": {"duration_s": 30.0},
  "camera": {"mode": "model"}
})";

class EpisodesTest : public ::testing::Test {
 protected:
  EpisodesTest() {
    scenario_ = testing::WriteScenarioWithSyntheticDemos(dir_.path(), "reach.json", kScenario, 3,
                                                         testing::SourceDir());
  }

  int Run(const std::string& out, const std::filesystem::path& model = {},
          std::vector<std::string> overrides = {}, std::filesystem::path scenario = {}) {
    RunOptions o;
    o.scenario = scenario.empty() ? scenario_ : scenario;
    o.out_dir = dir_ / out;
    o.model = model;
    o.overrides = std::move(overrides);
    o.progress = false;
    std::ostringstream sink;
    return RunCommand(o, sink);
  }

  std::filesystem::path Learn(const std::string& name, std::vector<std::string> overrides = {}) {
    LearnOptions o;
    o.scenario = scenario_;
    o.out_file = dir_ / name;
    o.overrides = std::move(overrides);
    std::ostringstream sink;
    EXPECT_EQ(LearnCommand(o, sink), kExitSuccess);
    return o.out_file;
  }

  void ExpectSameResults(const std::string& a, const std::string& b) {
    for (const char* name : {"metrics.json", "trajectory.csv", "events.jsonl", "model.json"}) {
      const std::string x = ReadFile(dir_ / a / name);
      EXPECT_FALSE(x.empty()) << name;
      EXPECT_EQ(x, ReadFile(dir_ / b / name)) << name << " differs between " << a << " and " << b;
    }
  }

  TempDir dir_;
  std::filesystem::path scenario_;
};

TEST_F(EpisodesTest, ASavedModelReproducesByteForByteWhatLearningAgainGives) {
  const auto model = Learn("model.json");
  Run("learned");
  Run("saved", model);
  ExpectSameResults("learned", "saved");
  const Json metrics = Json::parse(ReadFile(dir_ / "saved" / "metrics.json"));
  EXPECT_EQ(metrics["demonstration_source"], "files");
  EXPECT_EQ(metrics["demonstrations"], 3);
  EXPECT_GT(metrics["time_to_grasp_s"].get<double>(), 0.0) << metrics.dump(2);
  // The resolved scenario says where the model came from, and reruns to the same result.
  const Json resolved = Json::parse(ReadFile(dir_ / "saved" / "scenario.resolved.json"));
  EXPECT_EQ(resolved["dmp"]["model"], model.lexically_normal().string());
  EXPECT_EQ(Json::parse(ReadFile(dir_ / "learned" / "scenario.resolved.json"))["dmp"]["model"], "");
  Run("rerun", {}, {}, dir_ / "saved" / "scenario.resolved.json");
  ExpectSameResults("learned", "rerun");
}

// dmp.model in a scenario file resolves against the file's folder; the scenario's
// reproduction fields apply to the saved model exactly as to a model learned with them.
TEST_F(EpisodesTest, DmpModelInTheScenarioAndItsReproductionFields) {
  Learn("model.json");
  Json j = Json::parse(ReadFile(scenario_));
  j["dmp"]["model"] = "model.json";
  j["dmp"]["phase"] = "stopping";
  const auto with_model = dir_.Write("with_model.json", j.dump());
  Run("saved", {}, {}, with_model);
  Run("learned", {}, {"dmp/phase=stopping"});
  ExpectSameResults("learned", "saved");
  const DmpModel written = LoadDmpModel(dir_ / "saved" / "model.json");
  EXPECT_EQ(written.params.phase, "stopping");
}

TEST_F(EpisodesTest, BrokenOrFailingModelsAreRefused) {
  const auto model = Learn("model.json");
  Json j = Json::parse(ReadFile(model));
  j["kv"] = 9;
  const auto broken = dir_.Write("broken.json", j.dump());
  try {
    Run("broken", broken);
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(broken.string() + ": /kv: inconsistent model: kv must be 5"));
  }
  EXPECT_THROW(Run("absent", dir_ / "absent.json"), ScenarioError);
  // A model valid in itself but failing its checks (here made with a basis far too wide).
  j = Json::parse(ReadFile(model));
  DmpModel wide = DmpModelFromJson(j, "model");
  wide.params.basis_width = 2.7;
  const double dc = wide.duration_s / (wide.num_basis() - 1);
  wide.variance_s2 = 2.7 * 2.7 * dc * dc;
  SaveDmpModel(dir_ / "wide.json", wide);
  try {
    Run("wide", dir_ / "wide.json");
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the model " + (dir_ / "wide.json").string() +
                                    " fails its checks: the Gaussian basis is ill-conditioned"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "wide" / "metrics.json"));
  // Reproduction fields that the saved model cannot be stepped with are named: 20 ms
  // substeps suit the scenario's kp_max of 65, not the model's 1000.
  const auto stiff = Learn("stiff.json", {"dmp/kp_max=1000"});
  try {
    Run("coarse", stiff, {"dmp/max_substep_s=0.02"});
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("cannot be reproduced with this scenario's dmp fields: "
                                    "`dmp.max_substep_s <= 0.5 / sqrt(dmp.kp_max)`"));
  }
}

}  // namespace
}  // namespace valvesim
