#include "scenarios/dmp_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "dmp_synthetic_demos.hpp"
#include "scenarios/scenario_io.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

class DmpIoTest : public ::testing::Test {
 protected:
  static const DmpModel& Model() {
    static const DmpModel model = LearnDmp(testing::SyntheticDemos(), DmpParams{});
    return model;
  }

  // The error text of loading `j` from a file ("" when it loads).
  std::string ErrorOf(const Json& j) {
    const auto file = dir_.Write("model.json", j.dump(1));
    try {
      LoadDmpModel(file);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }

  std::string File() const { return (dir_ / "model.json").string(); }

  TempDir dir_;
};

// -I as 6 rows of 6: symmetric, not positive definite.
Json NegativeIdentity() {
  Json rows = Json::array();
  for (int r = 0; r < 6; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 6; ++c) row.push_back(r == c ? -1.0 : 0.0);
    rows.push_back(row);
  }
  return rows;
}

void ExpectSameModel(const DmpModel& a, const DmpModel& b) {
  EXPECT_EQ(JsonWriter::Write(a.params), JsonWriter::Write(b.params));
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.variance_s2, b.variance_s2);
  EXPECT_EQ(a.kv, b.kv);
  EXPECT_EQ(a.centers_s, b.centers_s);
  EXPECT_EQ(a.attractors, b.attractors);
  EXPECT_EQ(a.stiffness, b.stiffness);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.demo_durations_s, b.demo_durations_s);
  EXPECT_EQ(a.demo_sources, b.demo_sources);
  EXPECT_EQ(a.mean_pose, b.mean_pose);
}

TEST_F(DmpIoTest, SaveLoadReproducesBitForBit) {
  for (const char* orientation : {"rpy", "quaternion"}) {
    DmpParams p;
    p.orientation = orientation;
    p.phase = "stopping";
    const DmpModel model = LearnDmp(testing::SyntheticDemos(), p);
    const auto file = dir_ / "model.json";
    SaveDmpModel(file, model, "round trip");
    const DmpModel back = LoadDmpModel(file);
    ExpectSameModel(model, back);
    const DmpRollout a = Rollout(model, model.start, 0.05, model.duration_s + 5.0);
    const DmpRollout b = Rollout(back, back.start, 0.05, model.duration_s + 5.0);
    EXPECT_EQ(a.x, b.x) << orientation;
    EXPECT_EQ(a.tau_s, b.tau_s) << orientation;
    // Saving the loaded model gives the same bytes.
    EXPECT_EQ(DmpModelText(back, "round trip"), testing::ReadFile(file));
  }
}

TEST_F(DmpIoTest, TextIsVersionedAndReadable) {
  const std::string text = DmpModelText(Model(), "hello");
  EXPECT_EQ(text.rfind("{\n  \"format\": \"valvesim-dmp\",\n  \"version\": 2,\n  \"comment\": "
                       "\"hello\",\n  \"params\": {\n    \"num_basis\": 30,",
                       0),
            0u)
      << text.substr(0, 200);
  EXPECT_THAT(text, HasSubstr("\"demonstrations\": {\n    \"count\": 5,"));
  EXPECT_THAT(text, HasSubstr("\"sources\": [\"synthetic 0\", \"synthetic 1\","));
  // A pose is one line; a stiffness matrix is six.
  EXPECT_THAT(text, HasSubstr("\"goal\": [" + Json(Model().goal[0]).dump() + ", "));
  EXPECT_EQ(DmpModelFromJson(Json::parse(text), "text").attractors, Model().attractors);
}

TEST_F(DmpIoTest, WrongFormatOrVersionIsSaidFirst) {
  Json j = DmpModelToJson(Model());
  j["format"] = "valvesim-scenario";
  EXPECT_EQ(ErrorOf(j), File() +
                            ": /format: expected \"valvesim-dmp\" (a valvesim DMP model), got "
                            "the string \"valvesim-scenario\"");
  j = DmpModelToJson(Model());
  j["version"] = 3;
  EXPECT_EQ(ErrorOf(j), File() + ": /version: expected 2 (the version this build reads), got 3");
  j["version"] = 1;
  EXPECT_EQ(ErrorOf(j), File() +
                            ": /version: expected 2 (the version this build reads), got 1 (a "
                            "model of an older valvesim: learn it again with valvesim learn)");
  j.erase("format");
  EXPECT_THAT(ErrorOf(j), HasSubstr("/format: expected \"valvesim-dmp\" (a valvesim DMP model), "
                                    "got no format key"));
}

TEST_F(DmpIoTest, ErrorsNameFilePointerExpectedAndGot) {
  Json j = DmpModelToJson(Model());
  j.erase("kv");
  j["kvv"] = 5;
  j["stiffness"][3][2][1] = "x";
  j["attractors"].erase(j["attractors"].size() - 1);
  j["params"]["num_basiss"] = 3;
  const std::string e = ErrorOf(j);
  EXPECT_THAT(e, HasSubstr(File() + ": /kv: missing (a required key)"));
  EXPECT_THAT(e, HasSubstr(File() + ": /kvv: unknown key \"kvv\" (did you mean \"kv\"?)"));
  EXPECT_THAT(e, HasSubstr(File() + ": /stiffness/3/2/1: expected a finite number, got the "
                                    "string \"x\""));
  EXPECT_THAT(e, HasSubstr(File() + ": /params/num_basiss: unknown key \"num_basiss\" (did you "
                                    "mean \"num_basis\"?)"));
}

TEST_F(DmpIoTest, InconsistentModelsAreRejectedWithTheirPointer) {
  Json j = DmpModelToJson(Model());
  j["attractors"].erase(0);
  j["stiffness"][0] = NegativeIdentity();
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /attractors: expected 30 entries "
                                             "(params/num_basis), got 29"));
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /stiffness/0: expected a symmetric positive "
                                             "definite stiffness matrix"));
  j = DmpModelToJson(Model());
  j["params"]["num_basis"] = 1;
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /params/num_basis: `dmp.num_basis >= 2`, got 1"));
  j = DmpModelToJson(Model());
  j["params"].erase("kp");
  j["demonstrations"]["count"] = 4;
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /params/kp: missing (a required key)"));
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /demonstrations/durations_s: expected 4 entries "
                                             "(demonstrations/count), got 5"));
  j = DmpModelToJson(Model());
  j["centers_s"][3] = j["centers_s"][2];
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /centers_s/3: inconsistent model: centers_s must "
                                             "be i duration_s / (K - 1): entry 3 is "));
  j = DmpModelToJson(Model());
  j["variance_s2"] = 0.8 * j["duration_s"].get<double>() / 30;  // the old definition
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /variance_s2: inconsistent model: variance_s2 "
                                             "must be (basis_width duration_s / (K - 1))^2"));
  j = DmpModelToJson(Model());
  Json stiff = j["stiffness"][5];
  for (auto& row : stiff) {
    for (auto& v : row) v = v.get<double>() * 3.0;
  }
  j["stiffness"][5] = stiff;  // still positive definite, but stiffer than kp_max
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /stiffness/5: inconsistent model: stiffness 5 "
                                             "has eigenvalues in ["));
  j = DmpModelToJson(Model());
  j["mean_pose"].erase(0);
  EXPECT_EQ(ErrorOf(j), File() +
                            ": /mean_pose: inconsistent model: needs params/num_samples "
                            "(500) mean poses, got 499");
}

// Counts are bounded before anything is read, so a hostile file cannot ask for huge arrays.
TEST_F(DmpIoTest, CountsAreBounded) {
  Json j = DmpModelToJson(Model());
  j["centers_s"] = Json::array();
  for (int i = 0; i < 1001; ++i) j["centers_s"].push_back(i);
  j["demonstrations"]["count"] = 1000000;
  j["params"]["num_basis"] = 5000;
  const std::string e = ErrorOf(j);
  EXPECT_THAT(e, HasSubstr(File() + ": /centers_s: expected at most 1000 entries, got 1001"));
  EXPECT_THAT(e, HasSubstr(File() + ": /demonstrations/count: expected an integer in [0, "
                                    "100000], got 1000000"));
  EXPECT_THAT(e, HasSubstr(File() + ": /params/num_basis: expected "));
  j = DmpModelToJson(Model());
  j["attractors"][4][2] = std::numeric_limits<double>::infinity();  // written as null
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /attractors/4/2: expected a finite number, got "
                                             "null"));
  j = DmpModelToJson(Model());
  j["demonstrations"]["origin"] = 3;
  EXPECT_THAT(ErrorOf(j), HasSubstr(File() + ": /demonstrations/origin: expected a string, got"));
}

// The report written beside a model: every number, and the verdict.
TEST_F(DmpIoTest, ReportJsonCarriesEveryNumber) {
  const DmpReport r = ReportOnDmp(Model(), 0.05);
  const Json j = DmpReportToJson(Model(), r);
  EXPECT_EQ(j["format"], "valvesim-dmp-report");
  EXPECT_EQ(j["verdict"], "ok");
  EXPECT_EQ(j["fit_rms"]["yaw_VE_rad"].get<double>(), r.fit_rms[5]);
  EXPECT_EQ(j["condition_number"].get<double>(), r.condition_number);
  EXPECT_EQ(j["post_end_deviation_m"].get<double>(), r.post_end_deviation_m);
  EXPECT_EQ(j["rollout_duration_s"].get<double>(), 2.0 * Model().duration_s);
  EXPECT_EQ(DmpReportPath("out/m.json"), std::filesystem::path("out/m.report.json"));
  EXPECT_EQ(DmpReportPath("model"), std::filesystem::path("model.report.json"));
}

TEST_F(DmpIoTest, SyntaxErrorsAndMissingFilesNameTheFile) {
  const auto file = dir_.Write("broken.json", "{\"format\": \"valvesim-dmp\",\n \"version\": }");
  try {
    LoadDmpModel(file);
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(file.string() + ": invalid JSON: "));
    EXPECT_THAT(e.what(), HasSubstr("line 2"));
  }
  EXPECT_THROW(LoadDmpModel(dir_ / "absent.json"), ScenarioError);
}

}  // namespace
}  // namespace valvesim
