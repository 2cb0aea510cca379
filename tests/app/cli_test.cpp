// The valvesim executable's contract: exit codes, --help and --version, validate's output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <sstream>

#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs a shell command line, its stdout and stderr captured.
Result Shell(const std::string& cmd) {
  Result r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Result Cli(const std::string& args) {
  return Shell(std::string(VALVESIM_CLI) + " " + args + " 2>&1");
}

// valvesim with a file size limit of `blocks` (ulimit -f): its writes past it fail as on a full
// disk.
Result CliWithFileSizeLimit(int blocks, const std::string& args) {
  return Shell("sh -c 'ulimit -f " + std::to_string(blocks) + "; " + std::string(VALVESIM_CLI) +
               " " + args + "' 2>&1");
}

bool IsEmpty(const std::filesystem::path& dir) {
  return std::filesystem::directory_iterator(dir) == std::filesystem::directory_iterator();
}

TEST(Cli, HelpAndVersion) {
  EXPECT_EQ(Cli("--help").exit_code, 0);
  const Result v = Cli("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_THAT(v.output, HasSubstr("valvesim "));
  for (const char* sub :
       {"run", "validate", "schema", "demos", "learn", "rollout", "template", "render", "detect"}) {
    const Result h = Cli(std::string(sub) + " --help");
    EXPECT_EQ(h.exit_code, 0) << sub;
    EXPECT_THAT(h.output, HasSubstr("Usage")) << sub;
  }
}

// learn refuses an ill-conditioned fit with exit 2 and the cause; the shipped
// demonstrations learn, and their model rolls out.
TEST(Cli, LearnRefusesAnIllConditionedFitAndRollsOutAGoodOne) {
  TempDir dir;
  const std::string demos =
      (testing::SourceDir() / "scenarios" / "demos" / "demo_00.csv").string() + " " +
      (testing::SourceDir() / "scenarios" / "demos" / "demo_01.csv").string();
  const auto model = dir / "model.json";
  Result r = Cli("learn " + demos + " -o " + model.string() + " --set dmp/basis_width=3");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("valvesim: learn: refusing the model, nothing written: the "
                                  "Gaussian basis is ill-conditioned"));
  EXPECT_FALSE(std::filesystem::exists(model));
  r = Cli("learn " + demos + " -o " + model.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = Cli("rollout " + model.string() + " -o " + (dir / "r.csv").string() + " --from 1,2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = Cli("rollout " + model.string() + " -o " + (dir / "r.csv").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "r.csv"));
}

TEST(Cli, UnknownSubcommandOrOptionIsBadInput) {
  EXPECT_EQ(Cli("fly").exit_code, 2);
  EXPECT_EQ(Cli("run --warp 9").exit_code, 2);
}

TEST(Cli, ValidateReportsEveryMistakeWithItsPath) {
  TempDir dir;
  const auto bad = dir.Write("three.json", R"({
    "vehicle": {"mass_kg": "heavy"},
    "perturbations": [{"type": "shove", "start_s": 1}],
    "camera": {"width_px": 10}
  })");
  const Result r = Cli("validate " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("three.json: /vehicle/mass_kg: expected a number in (0, 1e+06], "
                                  "got the string \"heavy\""));
  EXPECT_THAT(
      r.output,
      HasSubstr("three.json: /perturbations/0/type: expected one of \"force\", \"impulse\""));
  EXPECT_THAT(r.output,
              HasSubstr("three.json: /camera/width_px: expected an integer in [16, 4096], got 10"));
}

TEST(Cli, ValidateAcceptsTheShippedScenarios) {
  for (const auto& entry :
       std::filesystem::directory_iterator(testing::SourceDir() / "scenarios")) {
    const auto p = entry.path();
    if (p.extension() != ".json" || p.filename() == "valvesim.schema.json") continue;
    const Result r = Cli("validate " + p.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_THAT(r.output, HasSubstr(": ok"));
  }
}

TEST(Cli, ValidateChecksManySetsOfOverridesInOneProcess) {
  TempDir dir;
  const std::string nominal = (testing::SourceDir() / "scenarios" / "nominal.json").string();
  const auto good = dir.Write("good.jsonl", R"(["camera/mode=model"]

["perturbations=[]", "task/valve_index=3"]
)");
  Result r = Cli("validate " + nominal + " --sets-file " + good.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("good.jsonl: ok (2 override sets)"));
  const auto bad = dir.Write("bad.jsonl", R"(["camera/mode=model"]
["vehicle/mas_kg=100"]
["vehicle/mass_kg=-1", "task/valve_index=7"]
["vehicle/initial_position_W_m/0=0.25"]
["demonstrations/files/0=missing.csv"]
)");
  r = Cli("validate " + nominal + " --set camera/mode=model --sets-file " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("bad.jsonl:2: --set vehicle/mas_kg=100: /vehicle/mas_kg: no "
                                  "such field in the scenario"));
  EXPECT_THAT(r.output, HasSubstr("bad.jsonl:3: "));
  EXPECT_THAT(r.output, HasSubstr("/vehicle/mass_kg: expected a number in (0, 1e+06], got -1"));
  EXPECT_THAT(r.output, HasSubstr("/task/valve_index: expected valve_index < the number of "
                                  "panel.valves, got 7 of 4"));
  // As validate: the initial state (the arm in the panel) and the files the scenario names.
  EXPECT_THAT(r.output, HasSubstr("bad.jsonl:4: " + nominal +
                                  ": /vehicle/initial_position_W_m: the initial state is in "
                                  "contact: arm_wrist touches panel"));
  EXPECT_THAT(r.output, HasSubstr("bad.jsonl:5: " + nominal +
                                  " (with --set): /demonstrations/files/0: file not found"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("bad.jsonl:1:")));
  const auto broken = dir.Write("broken.jsonl", "{\"camera/mode\": \"model\"}\n");
  r = Cli("validate " + nominal + " --sets-file " + broken.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("broken.jsonl:1: expected a JSON array of \"pointer=value\""));
}

TEST(Cli, RunWithABadScenarioExitsTwoAndWritesNothing) {
  TempDir dir;
  const auto bad = dir.Write("bad.json", R"({"sim": {"physics_dt_s": 0}})");
  const Result r = Cli("run " + bad.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.output, HasSubstr("/sim/physics_dt_s"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "metrics.json"));
}

TEST(Cli, SchemaPrintsAJsonSchema) {
  const Result r = Cli("schema");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("\"$schema\": \"https://json-schema.org/draft/2020-12/schema\""));
}

// A passive episode: no controller, no model, no demonstrations; it runs its duration.
TEST(Cli, RunModePassiveRunsTheVehicleAloneForItsDuration) {
  TempDir dir;
  const auto scenario =
      dir.Write("drift.json", R"({"sim": {"duration_s": 2.0}, "camera": {"mode": "model"}})");
  const auto out = dir / "out";
  const Result r =
      Cli("run " + scenario.string() + " --mode passive --no-progress -o " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("valvesim: SUCCESS (passive: a passive episode"));
  EXPECT_THAT(r.output, HasSubstr("  RMS to demos      - mm\n"));
  EXPECT_THAT(r.output, HasSubstr("  detection rate    "));
  EXPECT_FALSE(std::filesystem::exists(out / "model.json"));
  const std::string metrics = testing::ReadFile(out / "metrics.json");
  EXPECT_THAT(metrics, HasSubstr("\"outcome\": \"passive\""));
  EXPECT_THAT(metrics, HasSubstr("\"demonstration_source\": \"none\""));
  // No controller ticked: the phase column is NaN on every row.
  const std::string csv = testing::ReadFile(out / "trajectory.csv");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  ASSERT_EQ(line.rfind("t_s,task_phase,control_level,", 0), 0u) << line;
  int rows = 0;
  while (std::getline(lines, line)) {
    EXPECT_NE(line.find(",nan,nan,"), std::string::npos) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 21);  // 10 Hz over 2 s: t = 0 (the initial state) to 1.9, and the end at 2.0
  // The resolved scenario names the shipped schema, so editors validate it.
  const std::string resolved = testing::ReadFile(out / "scenario.resolved.json");
  EXPECT_EQ(resolved.find("{\n  \"$schema\": \""), 0u) << resolved.substr(0, 200);
  EXPECT_THAT(resolved, HasSubstr("valvesim.schema.json\""));
}

TEST(Cli, RunModeIsCheckedBeforeAnyWork) {
  TempDir dir;
  Result r = Cli("run --mode drift -o " + (dir / "a").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--mode"));
  r = Cli("run --mode passive --model " + (dir / "m.json").string() + " -o " +
          (dir / "b").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("--model: a passive episode (--mode passive) reproduces no model"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a"));
  EXPECT_FALSE(std::filesystem::exists(dir / "b"));
}

// A full disk (here a file size limit, which fails the writes the same way) is the machine's
// problem: exit 2, a message naming the file and the system's reason, nothing published.
TEST(Cli, RunThatCannotWriteItsOutputsExitsTwoAndPublishesNothing) {
  TempDir dir;
  const Result r = CliWithFileSizeLimit(
      64, "run " + (testing::SourceDir() / "scenarios" / "nominal.json").string() +
              " --set camera/mode=model --set sim/duration_s=30 --no-progress -o " +
              (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("valvesim: output error: cannot write "));
  EXPECT_THAT(r.output, HasSubstr("File too large"));
  EXPECT_TRUE(IsEmpty(dir.path()));
}

// The same for the video, which is written while the run goes: its first write past the limit
// (a 1 MB file size limit, 3 s of 10 Hz frames of ~48 kB) stops the run.
TEST(Cli, RunWhoseVideoCannotBeWrittenExitsTwoAndPublishesNothing) {
  TempDir dir;
  const Result r = CliWithFileSizeLimit(
      2000, "run " + (testing::SourceDir() / "scenarios" / "nominal.json").string() +
                " --set sim/duration_s=3 --set output/video=true --no-progress -o " +
                (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("valvesim: output error: cannot write "));
  EXPECT_THAT(r.output, HasSubstr("camera.avi: File too large"));
  EXPECT_TRUE(IsEmpty(dir.path()));
}

// The same for a bag, written while the run goes (0.92 MB a camera frame; a 10 MB limit).
TEST(Cli, RunWhoseBagCannotBeWrittenExitsTwoAndPublishesNothing) {
  TempDir dir;
  const Result r = CliWithFileSizeLimit(
      20000, "run " + (testing::SourceDir() / "scenarios" / "nominal.json").string() +
                 " --set sim/duration_s=3 --no-progress -o " + (dir / "out").string() + " --bag " +
                 (dir / "run.bag").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("valvesim: output error: cannot write "));
  EXPECT_THAT(r.output, HasSubstr("run.bag: Error writing to file"));
  EXPECT_THAT(r.output, HasSubstr("File too large"));
  EXPECT_TRUE(IsEmpty(dir.path()));
}

}  // namespace
}  // namespace valvesim
