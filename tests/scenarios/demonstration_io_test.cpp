#include "scenarios/demonstration_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dmp_synthetic_demos.hpp"
#include "scenarios/scenario_io.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

const std::string kHeader(kDemonstrationCsvHeader);

// The error text of parsing `text` as file "demo.csv" ("" when it parses).
std::string ErrorOf(const std::string& text) {
  try {
    ParseDemonstrationCsv(text, "demo.csv");
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(DemonstrationIo, RoundTripIsExact) {
  TempDir dir;
  const Demonstration d = testing::SyntheticDemos().front();
  const auto file = dir / "demo.csv";
  WriteDemonstrationCsv(file, d);
  const Demonstration back = ReadDemonstrationCsv(file);
  EXPECT_EQ(back.t_s, d.t_s);
  EXPECT_EQ(back.p_VE_V_m, d.p_VE_V_m);
  EXPECT_EQ(back.rpy_VE_rad, d.rpy_VE_rad);
  EXPECT_EQ(back.source, file.string());
  const std::string text = testing::ReadFile(file);
  EXPECT_THAT(text, HasSubstr("# source: synthetic 0\n" + kHeader + "\n"));
  // Only the file itself: the temporary was renamed into place.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}

TEST(DemonstrationIo, AcceptsCommentsBlankLinesSpacesAndCrLf) {
  const Demonstration d = ParseDemonstrationCsv(
      "# recorded with a joystick\r\n\r\n" + kHeader +
          "\r\n 0, 0.1 ,0.2,0.3,0,0,3.1\r\n# pause\r\n0.5,0,0,0,1e-3,-2,-3.1\r\n",
      "joystick.csv");
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d.t_s[1], 0.5);
  EXPECT_EQ(d.p_VE_V_m[0], Vec3(0.1, 0.2, 0.3));
  EXPECT_EQ(d.rpy_VE_rad[1], Vec3(1e-3, -2, -3.1));  // read as written; learning unwraps
  EXPECT_EQ(d.source, "joystick.csv");
}

TEST(DemonstrationIo, ErrorsNameFileLineColumnExpectedAndGot) {
  const std::string row0 = "0,0,0,0,0,0,0\n";
  EXPECT_EQ(ErrorOf(kHeader + "\n" + row0 + "0.1,0,abc,0,0,0,0\n"),
            "demo.csv: line 3, column 3 (y_VE_V_m): expected a finite number, got \"abc\"");
  EXPECT_EQ(ErrorOf("# c\n" + kHeader + "\n" + row0 + "0.1,0,0,0,0,0,nan\n"),
            "demo.csv: line 4, column 7 (yaw_VE_rad): expected a finite number, got \"nan\"");
  EXPECT_EQ(ErrorOf(kHeader + "\n" + row0 + "0.1,0,0,0,0,0\n"),
            "demo.csv: line 3: expected 7 comma-separated numbers, got 6 fields");
  EXPECT_EQ(ErrorOf(kHeader + "\n0.2,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n"),
            "demo.csv: line 3, column 1 (t_s): expected a time > 0.2 (time must increase "
            "strictly), got 0.1");
  EXPECT_EQ(ErrorOf("t_s,x_VE_V_m,y_VE_V_m,z_VE_V_m,roll,pitch_VE_rad,yaw_VE_rad\n" + row0),
            "demo.csv: line 1, column 5 (roll_VE_rad): expected the header name "
            "\"roll_VE_rad\", got \"roll\"");
  EXPECT_THAT(ErrorOf(row0 + "1,0,0,0,0,0,0\n"),
              HasSubstr("demo.csv: line 1: expected the header \"t_s,x_VE_V_m,"));
  EXPECT_EQ(ErrorOf(kHeader + "\n" + row0),
            "demo.csv: expected at least 2 data rows after the header, got 1");
  EXPECT_THAT(ErrorOf("# only a comment\n"), HasSubstr("got no data lines"));
  // Every problem at once, one per line.
  EXPECT_EQ(ErrorOf(kHeader + "\n" + row0 + "x,0,0,0,0,0,0\n1,0,0,0,0,,0\n"),
            "demo.csv: line 3, column 1 (t_s): expected a finite number, got \"x\"\n"
            "demo.csv: line 4, column 6 (pitch_VE_rad): expected a finite number, got \"\"");
}

TEST(DemonstrationIo, MissingFileAndBadWritesAreReported) {
  TempDir dir;
  try {
    ReadDemonstrationCsv(dir / "absent.csv");
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("absent.csv"));
  }
  Demonstration bad = testing::SyntheticDemos().front();
  bad.t_s[5] = bad.t_s[4];
  EXPECT_THROW(WriteDemonstrationCsv(dir / "bad.csv", bad), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.csv"));
  // A destination that cannot be replaced (a folder): an error naming it, no temporary left.
  std::filesystem::create_directories(dir / "taken.csv");
  try {
    WriteDemonstrationCsv(dir / "taken.csv", testing::SyntheticDemos().front());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("taken.csv"));
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()),
                          std::filesystem::directory_iterator()),
            1);
}

// The scenario lists demonstration files relative to itself; missing ones are errors with
// their JSON pointer.
TEST(DemonstrationIo, ScenarioFilesResolveAgainstTheScenarioFolder) {
  TempDir dir;
  std::filesystem::create_directories(dir / "demos");
  WriteDemonstrationCsv(dir / "demos" / "a.csv", testing::SyntheticDemos().front());
  LoadOptions options;
  options.data_dir = testing::SourceDir();
  const auto file = dir.Write("s.json", R"({"demonstrations": {"files": ["demos/a.csv"]}})");
  const Scenario s = LoadScenarioFile(file, options);
  ASSERT_EQ(s.demonstrations.files.size(), 1u);
  EXPECT_EQ(ReadDemonstrationCsv(s.demonstrations.files[0]).size(), 400u);
  const auto bad =
      dir.Write("b.json", R"({"demonstrations": {"files": ["demos/a.csv", "x.csv"]}})");
  try {
    LoadScenarioFile(bad, options);
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(bad.string() + ": /demonstrations/files/1: file not found: " +
                                    (dir / "x.csv").string()));
  }
  const auto none = dir.Write("c.json", R"({"demonstrations": {"pilot_count": 0}})");
  try {
    LoadScenarioFile(none, options);
    FAIL() << "no exception";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(),
                HasSubstr(none.string() +
                          ": /demonstrations/pilot_count: "
                          "expected pilot_count >= 1 when demonstrations.files and dmp.model "
                          "are empty, got 0"));
  }
}

}  // namespace
}  // namespace valvesim
