#include "scenarios/scenario_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using valvesim::testing::TempDir;

class ScenarioIoTest : public ::testing::Test {
 protected:
  ScenarioIoTest() {
    // A data folder of our own, so the default asset path resolves without the real assets.
    std::filesystem::create_directories(dir_.path() / "data" / "assets");
    dir_.Write("data/assets/panel_template.png", "png");
    options_.data_dir = dir_.path() / "data";
  }

  Scenario Load(const std::string& json) {
    return LoadScenarioFile(dir_.Write("s.json", json), options_);
  }

  // The full error text of loading `json` ("" when it loads).
  std::string ErrorOf(const std::string& json) {
    try {
      Load(json);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }

  TempDir dir_;
  LoadOptions options_;
};

TEST_F(ScenarioIoTest, GoodFileSetsFieldsAndKeepsDefaults) {
  const Scenario s = Load(R"({
    "name": "t", "seed": 9,
    "vehicle": {"mass_kg": 100.5, "initial_position_W_m": [1, 2, 3]},
    "perturbations": [{"type": "impulse", "start_s": 2, "impulse_Ns": [0, 10, 0]}]
  })");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.seed, 9u);
  EXPECT_DOUBLE_EQ(s.vehicle.mass_kg, 100.5);
  EXPECT_EQ(s.vehicle.initial_position_W_m, Vec3(1, 2, 3));
  EXPECT_DOUBLE_EQ(s.vehicle.inertia_kgm2.x(), 8.0);  // default kept
  ASSERT_EQ(s.perturbations.size(), 1u);
  EXPECT_EQ(s.perturbations[0].type, "impulse");
  EXPECT_EQ(s.perturbations[0].frame, "body");  // element default
  EXPECT_EQ(s.vehicle.thrusters.size(), 5u);
  EXPECT_TRUE(std::filesystem::path(s.panel.template_image).is_absolute());
}

TEST_F(ScenarioIoTest, UnknownKeyIsNamedWithItsPathAndASuggestion) {
  const std::string e = ErrorOf(R"({"vehicle": {"mass_kgs": 3}})");
  EXPECT_THAT(e, HasSubstr("s.json: /vehicle/mass_kgs: unknown key \"mass_kgs\""));
  EXPECT_THAT(e, HasSubstr("did you mean \"mass_kg\"?"));
}

TEST_F(ScenarioIoTest, WrongTypeSaysWhatWasExpectedAndFound) {
  EXPECT_THAT(
      ErrorOf(R"({"sim": {"duration_s": "long"}})"),
      HasSubstr("/sim/duration_s: expected a number in (0, 36000], got the string \"long\""));
  EXPECT_THAT(ErrorOf(R"({"task": {"valve_index": 1.5}})"),
              HasSubstr("/task/valve_index: expected an integer in [0, 1e+06], got 1.5"));
  EXPECT_THAT(ErrorOf(R"({"arm": {"roll": {"continuous": 1}}})"),
              HasSubstr("/arm/roll/continuous: expected true or false, got 1"));
  EXPECT_THAT(ErrorOf(R"({"perturbations": {"type": "force"}})"),
              HasSubstr("/perturbations: expected an array, got an object"));
}

TEST_F(ScenarioIoTest, OutOfRangeValuesAreRejected) {
  EXPECT_THAT(
      ErrorOf(R"({"perturbations": [{"start_s": 1, "duration_s": -2, "force_N": [1, 0, 0]}]})"),
      HasSubstr("/perturbations/0/duration_s: expected a number in (0, 1e+06], got -2"));
  EXPECT_THAT(ErrorOf(R"({"vehicle": {"inertia_kgm2": [8, 0, 8]}})"),
              HasSubstr("/vehicle/inertia_kgm2/1: expected a number in (0, 1e+06], got 0"));
  EXPECT_THAT(
      ErrorOf(R"({"vehicle": {"linear_damping": [1, 2, 3]}})"),
      HasSubstr("/vehicle/linear_damping: expected an array of 6 numbers, got an array of 3"));
  EXPECT_THAT(ErrorOf(R"({"current": {"model": "tidal"}})"),
              HasSubstr("/current/model: expected one of \"none\", \"constant\", \"step\", "
                        "\"gauss_markov\", got the string \"tidal\""));
}

TEST_F(ScenarioIoTest, AnOverrideOfInvalidUtf8IsRejected) {
  // Found by the override fuzzer: a bare word of invalid bytes could not be written back out.
  options_.overrides = {
      "vehicle/mass_kg=\xcf\xcf\xcf\xf1"
      "camera"};
  EXPECT_THAT(ErrorOf("{}"), HasSubstr("/vehicle/mass_kg: expected UTF-8 text, got invalid bytes"));
  options_.overrides = {"name=\xff"};
  EXPECT_THAT(ErrorOf("{}"), HasSubstr("/name: expected UTF-8 text"));
}

TEST_F(ScenarioIoTest, NanThroughAnOverrideIsRejected) {
  options_.overrides = {"vehicle/mass_kg=NaN"};
  EXPECT_THAT(
      ErrorOf("{}"),
      HasSubstr("/vehicle/mass_kg: expected a number in (0, 1e+06], got the string \"NaN\""));
}

TEST_F(ScenarioIoTest, MissingReferencedFileIsNamed) {
  const std::string e = ErrorOf(R"({"panel": {"template_image": "nope.png"}})");
  EXPECT_THAT(e, HasSubstr("/panel/template_image: file not found: "));
  EXPECT_THAT(e, HasSubstr("nope.png"));
}

TEST_F(ScenarioIoTest, SyntaxErrorGivesLineAndColumn) {
  EXPECT_THAT(ErrorOf("{\n  \"seed\": 1,\n}"),
              HasSubstr("s.json: invalid JSON: parse error at line 3, column 1"));
}

TEST_F(ScenarioIoTest, EveryMistakeIsReportedNotOnlyTheFirst) {
  try {
    Load(R"({"vehicle": {"mass_kg": -1}, "camera": {"rate_hz": 7}, "task": {"valve_index": 9},
             "sim": {"foo": 1}})");
    FAIL() << "expected ScenarioError";
  } catch (const ScenarioError& e) {
    ASSERT_EQ(e.errors().size(), 4u) << e.what();
    EXPECT_THAT(e.what(), HasSubstr("/vehicle/mass_kg"));
    EXPECT_THAT(e.what(), HasSubstr("/sim/foo: unknown key"));
    EXPECT_THAT(e.what(),
                HasSubstr("/camera/rate_hz: expected a rate that divides the physics rate"));
    EXPECT_THAT(e.what(), HasSubstr("/task/valve_index: expected valve_index < the number of "
                                    "panel.valves, got 9 of 4"));
  }
}

TEST_F(ScenarioIoTest, CrossFieldChecksNameTheirPath) {
  EXPECT_THAT(ErrorOf(R"({"arm": {"elbow": {"initial_rad": 2.0}}})"),
              HasSubstr("/arm/elbow/initial_rad: expected min_rad <= initial_rad <= max_rad "
                        "(unless continuous), got 2 outside [-1.22, 0.645]"));
  EXPECT_THAT(
      ErrorOf(
          R"({"perturbations": [{"type": "impulse", "impulse_Ns": [1,0,0], "force_N": [1,0,0]}]})"),
      HasSubstr("/perturbations/0/force_N: expected no force_N on a push of type \"impulse\""));
  EXPECT_THAT(ErrorOf(R"({"vehicle": {"added_mass_kg": [49, 60, 49]}})"),
              HasSubstr("/vehicle/added_mass_kg: expected equal values on the three axes "
                        "(isotropic added mass), got [49, 60, 49]"));
}

TEST_F(ScenarioIoTest, CameraOcclusionsAndThrusterFailuresLoadAndAreChecked) {
  const Scenario s = Load(R"({
    "camera_occlusions": [{"start_s": 20, "duration_s": 6}],
    "thruster_failures": [{"thruster": 4, "start_s": 15, "thrust_factor": 0.5}]})");
  ASSERT_EQ(s.camera_occlusions.size(), 1u);
  EXPECT_DOUBLE_EQ(s.camera_occlusions[0].duration_s, 6.0);
  ASSERT_EQ(s.thruster_failures.size(), 1u);
  EXPECT_EQ(s.thruster_failures[0].thruster, 4);
  EXPECT_DOUBLE_EQ(s.thruster_failures[0].thrust_factor, 0.5);
  const std::string e = ErrorOf(R"({"sim": {"duration_s": 30},
    "camera_occlusions": [{"start_s": 31}, {"start_s": 1, "duration_s": 0}],
    "thruster_failures": [{"thruster": 5}, {"thruster": -1}, {"start_s": 40},
                          {"thrust_factor": 1.5}]})");
  EXPECT_THAT(e, HasSubstr("/camera_occlusions/0/start_s: expected start_s < sim.duration_s, "
                           "got start_s = 31 >= duration_s = 30"));
  EXPECT_THAT(e, HasSubstr("/camera_occlusions/1/duration_s: expected a number in (0, 1e+06], "
                           "got 0"));
  EXPECT_THAT(e, HasSubstr("/thruster_failures/0/thruster: expected thruster < the number of "
                           "vehicle.thrusters, got 5 of 5"));
  EXPECT_THAT(e, HasSubstr("/thruster_failures/1/thruster: expected an integer in [0, 1e+06], "
                           "got -1"));
  EXPECT_THAT(e, HasSubstr("/thruster_failures/2/start_s: expected start_s < sim.duration_s, "
                           "got start_s = 40"));
  EXPECT_THAT(e, HasSubstr("/thruster_failures/3/thrust_factor: expected a number in [0, 1]"));
}

TEST_F(ScenarioIoTest, OverridesSetAnyResolvedFieldAndRejectUnknownOnes) {
  options_.overrides = {"/vehicle/thrusters/4/max_thrust_N=80", "camera/mode=model", "seed=77"};
  const Scenario s = Load("{}");
  EXPECT_DOUBLE_EQ(s.vehicle.thrusters[4].max_thrust_N, 80.0);
  EXPECT_EQ(s.camera.mode, "model");
  EXPECT_EQ(s.seed, 77u);
  options_.overrides = {"vehicle/mas_kg=3"};
  EXPECT_THAT(ErrorOf("{}"), HasSubstr("--set vehicle/mas_kg=3: /vehicle/mas_kg: no such field"));
  options_.overrides = {"no-equals-sign"};
  EXPECT_THAT(ErrorOf("{}"), HasSubstr("expected path=value"));
}

TEST_F(ScenarioIoTest, ALaterOverrideNamesTheDefaultsOfAnEarlierOne) {
  // A sweep sets the pushes, then draws each one's time and impulse.
  options_.overrides = {R"(perturbations=[{"type": "impulse"}, {"type": "impulse"}])",
                        "perturbations/1/start_s=12.5", "perturbations/1/impulse_Ns=[3,4,0]"};
  const Scenario s = Load("{}");
  ASSERT_EQ(s.perturbations.size(), 2u);
  EXPECT_DOUBLE_EQ(s.perturbations[1].start_s, 12.5);
  EXPECT_DOUBLE_EQ(s.perturbations[1].impulse_Ns.y(), 4.0);
  EXPECT_DOUBLE_EQ(s.perturbations[0].start_s, PushParams{}.start_s);
  // A rejected value is never replaced by its default on the way.
  options_.overrides = {"vehicle/mass_kg=-1", R"(perturbations=[{"type": "impulse"}])",
                        "perturbations/0/start_s=3"};
  EXPECT_THAT(ErrorOf("{}"), HasSubstr("--set perturbations/0/start_s=3: /perturbations/0/start_s: "
                                       "no such field"));
  options_.overrides = {R"(perturbations=[{"type": "impulse"}])", "perturbations/1/start_s=3"};
  EXPECT_THAT(ErrorOf("{}"), HasSubstr("/perturbations/1/start_s: no such field"));
}

TEST_F(ScenarioIoTest, SeedOptionWins) {
  options_.override_seed = true;
  options_.seed = 1234;
  EXPECT_EQ(Load(R"({"seed": 5})").seed, 1234u);
}

TEST_F(ScenarioIoTest, ResolvedScenarioReloadsToItself) {
  const Scenario s = Load(
      R"({"vehicle": {"mass_kg": 97}, "perturbations": [{"start_s": 3, "force_N": [0, 5, 0]}]})");
  const Json resolved = ScenarioToJson(s);
  const Scenario again = LoadScenarioJson(resolved, "resolved", dir_.path(), options_);
  EXPECT_EQ(ScenarioToJson(again).dump(), resolved.dump());
  EXPECT_TRUE(resolved.contains("camera"));
  EXPECT_EQ(resolved["vehicle"]["thrusters"].size(), 5u);
}

TEST_F(ScenarioIoTest, SchemaKeyIsAcceptedAndResolvedAgainstTheFilesFolder) {
  // A relative reference names the schema beside the file, as editors read it; it stays
  // right from the resolved scenario written elsewhere.
  const Scenario relative = Load(R"({"$schema": "../valvesim.schema.json"})");
  EXPECT_EQ(relative.schema,
            (dir_.path().parent_path() / "valvesim.schema.json").lexically_normal().string());
  // A URI is kept as it is.
  const Scenario uri = Load(R"({"$schema": "https://json-schema.example/valvesim.json"})");
  EXPECT_EQ(uri.schema, "https://json-schema.example/valvesim.json");
  const Scenario file_uri = Load(R"({"$schema": "file:///opt/valvesim.schema.json"})");
  EXPECT_EQ(file_uri.schema, "file:///opt/valvesim.schema.json");
  // Absent: the data folder's schema.
  const Scenario absent = Load("{}");
  EXPECT_EQ(absent.schema, (options_.data_dir / "scenarios" / "valvesim.schema.json").string());
  // Written out first, so that the resolved file opens with its schema too.
  const Json resolved = ScenarioToJson(relative);
  EXPECT_EQ(resolved.begin().key(), "$schema");
  EXPECT_EQ(resolved["$schema"], relative.schema);
  EXPECT_EQ(LoadScenarioJson(resolved, "resolved", dir_.path() / "elsewhere", options_).schema,
            relative.schema);
}

TEST_F(ScenarioIoTest, SchemaKeyMustBeAString) {
  EXPECT_THAT(ErrorOf(R"({"$schema": 3})"), HasSubstr("/$schema: expected a string, got 3"));
}

TEST_F(ScenarioIoTest, UnreadableFileIsAnError) {
  EXPECT_THROW(LoadScenarioFile(dir_.path() / "absent.json", options_), ScenarioError);
}

TEST_F(ScenarioIoTest, StrictJsonAndReferencesToItselfAreErrors) {
  EXPECT_THAT(ErrorOf(R"({"seed": 1, "seed": 2})"), HasSubstr("s.json: /seed: duplicate key"));
  EXPECT_THAT(ErrorOf(R"({"seed": 1e999})"), HasSubstr("within a double's range"));
  EXPECT_THAT(ErrorOf(R"({"demonstrations": {"files": ["s.json"]}})"),
              HasSubstr("/demonstrations/files/0: expected a demonstration CSV file, got the "
                        "scenario file itself"));
  options_.overrides = {R"(current={"model": "step", "model": "none"})"};
  EXPECT_THAT(ErrorOf("{}"), HasSubstr("/current/model: duplicate key"));
  options_.overrides = {"vehicle/mass_kg=1e999"};
  EXPECT_THAT(ErrorOf("{}"), HasSubstr("--set vehicle/mass_kg=1e999: /vehicle/mass_kg: expected "
                                       "numbers within a double's range"));
}

TEST_F(ScenarioIoTest, InputFilesAreRegularAndBounded) {
  const auto big = dir_.Write("big.json", "{}");
  std::filesystem::resize_file(big, kMaxInputFileBytes + 1);
  EXPECT_THROW(ReadTextFile(big), ScenarioError);
  try {
    ReadTextFile("/dev/zero");
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/zero: expected a regular file, got a device"));
  }
  EXPECT_EQ(ReadTextFile(dir_.Write("t.txt", "abc")), "abc");
}

}  // namespace
}  // namespace valvesim
