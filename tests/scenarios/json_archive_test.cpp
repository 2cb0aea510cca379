// Strict JSON parsing, input-file checks and the rules of the field lists as the JSON reader
// and the schema writer see them (scenarios/json_archive.hpp).
#include "scenarios/json_archive.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/scenario.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::vector<LoadError> ParseErrors(const std::string& text) {
  std::vector<LoadError> errors;
  EXPECT_FALSE(ParseJsonStrict(text, &errors).has_value()) << text;
  return errors;
}

TEST(ParseJsonStrict, AcceptsWellFormedDocuments) {
  std::vector<LoadError> errors;
  const auto j = ParseJsonStrict(R"({"a": [1, {"b": 2}, {"b": 3}], "c": {"d": null}})", &errors);
  ASSERT_TRUE(j.has_value());
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ((*j)["a"][2]["b"], 3);
}

TEST(ParseJsonStrict, DuplicateKeysAreErrorsWithTheirPointer) {
  const auto errors =
      ParseErrors(R"({"a": [0, {"x": 1, "x": 2}], "b~/c": 1, "b~/c": 2, "y": 1, "y": 1})");
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0].pointer, "/a/1/x");
  EXPECT_THAT(errors[0].message, HasSubstr("duplicate key \"x\""));
  EXPECT_EQ(errors[1].pointer, "/b~0~1c");  // RFC 6901 escapes
  EXPECT_EQ(errors[2].pointer, "/y");
}

TEST(ParseJsonStrict, NumbersBeyondADoubleAreErrors) {
  const auto errors = ParseErrors(R"({"seed": 1e999})");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_THAT(errors[0].message, HasSubstr("within a double's range"));
  EXPECT_THAT(errors[0].message, HasSubstr("1e999"));
}

TEST(ParseJsonStrict, NestingIsLimitedAtTheTopAndInAField) {
  const std::string deep(100000, '[');
  EXPECT_THAT(ParseErrors(deep + std::string(100000, ']'))[0].message,
              HasSubstr("nested at most 64 levels"));
  EXPECT_THAT(ParseErrors("{\"seed\": " + deep + std::string(100000, ']') + "}")[0].message,
              HasSubstr("nested at most 64 levels"));
  std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  std::vector<LoadError> errors;
  EXPECT_TRUE(ParseJsonStrict(ok, &errors).has_value());
}

TEST(ParseJsonStrict, SyntaxErrorsKeepTheirLineAndColumn) {
  const auto errors = ParseErrors("{\n  \"a\": 1,\n}");
  EXPECT_THAT(errors[0].message, HasSubstr("invalid JSON: parse error at line 3, column 1"));
}

TEST(InputFileProblem, NamesWhatIsInTheWay) {
  testing::TempDir dir;
  EXPECT_EQ(InputFileProblem(dir.Write("f.txt", "x")), "");
  EXPECT_THAT(InputFileProblem(dir / "none"), HasSubstr("file not found"));
  EXPECT_THAT(InputFileProblem(dir.path()), HasSubstr("got a folder"));
  EXPECT_THAT(InputFileProblem("/dev/zero"), HasSubstr("a device, pipe or socket"));
  fs::create_symlink(dir / "loop", dir / "loop");
  EXPECT_THAT(InputFileProblem(dir / "loop"), HasSubstr("a symbolic link loop"));
  EXPECT_THAT(InputFileProblem(dir / "f.txt" / "below"), HasSubstr("file not found"));
}

TEST(JsonReader, RulesAreReportedAtTheirPathWithWhatWasFound) {
  std::vector<LoadError> errors;
  Scenario s;
  JsonReader reader("", &errors);
  reader.Read(Json::parse(R"({"pilot": {"speed_min_m_s": 0.05, "speed_max_m_s": 0.04},
                              "arm": {"elbow_offset_m": [0.2, 0.01, 0]}})"),
              &s);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0].pointer, "/arm/elbow_offset_m/1");
  EXPECT_THAT(errors[0].message, HasSubstr("a planar arm"));
  EXPECT_EQ(errors[1].pointer, "/pilot/speed_max_m_s");
  EXPECT_EQ(errors[1].message,
            "expected speed_max_m_s >= speed_min_m_s, got speed_max_m_s = 0.04 < speed_min_m_s = "
            "0.05");
}

TEST(JsonReader, ArraysAreLimitedInLength) {
  std::vector<LoadError> errors;
  Scenario s;
  JsonReader reader("", &errors);
  Json pushes = Json::array();
  for (int i = 0; i < 1001; ++i) pushes.push_back(Json::object());
  reader.Read(Json{{"perturbations", pushes}}, &s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].pointer, "/perturbations");
  EXPECT_EQ(errors[0].message, "expected at most 1000 entries, got 1001");
}

TEST(SchemaWriter, StatesTheDefaultBoundAndTheRules) {
  const Json schema = SchemaWriter::Write(Scenario{}, "t");
  const Json& mass = schema["properties"]["vehicle"]["properties"]["mass_kg"];
  EXPECT_EQ(mass["exclusiveMinimum"], 0.0);
  EXPECT_EQ(mass["maximum"], kDefaultMagnitude);
  const Json& rules = schema["properties"]["pilot"]["x-valvesim-rules"];
  ASSERT_TRUE(rules.is_array());
  EXPECT_EQ(rules.size(), 10u);
  EXPECT_EQ(rules[0]["field"], "speed_max_m_s");
  EXPECT_EQ(rules[0]["rule"], "speed_max_m_s >= speed_min_m_s");
  EXPECT_TRUE(schema.contains("x-valvesim-rules"));  // the cross-section rules, at the root
  EXPECT_EQ(schema["properties"]["perturbations"]["maxItems"], 1000);
}

}  // namespace
}  // namespace valvesim
