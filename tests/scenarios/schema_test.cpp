#include <gtest/gtest.h>

#include "scenarios/scenario_io.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

// The committed schema is generated from the same field lists the loader walks; it must be
// regenerated (valvesim schema -o scenarios/valvesim.schema.json) whenever a field changes.
TEST(Schema, CommittedSchemaMatchesTheCode) {
  const auto committed =
      testing::ReadFile(testing::SourceDir() / "scenarios" / "valvesim.schema.json");
  EXPECT_EQ(committed, ScenarioJsonSchema().dump(2) + "\n")
      << "scenarios/valvesim.schema.json is stale: run `valvesim schema -o "
         "scenarios/valvesim.schema.json`";
}

TEST(Schema, EveryFieldIsDocumentedAndObjectsAreClosed) {
  const Json schema = ScenarioJsonSchema();
  std::function<void(const Json&, const std::string&)> walk = [&](const Json& s,
                                                                  const std::string& path) {
    if (s.value("type", "") == "object") {
      EXPECT_EQ(s.at("additionalProperties"), false) << path;
      for (const auto& [name, prop] : s.at("properties").items()) {
        EXPECT_TRUE(prop.contains("description")) << path << "/" << name;
        walk(prop, path + "/" + name);
      }
    } else if (s.value("type", "") == "array" && s.contains("items")) {
      walk(s.at("items"), path + "/items");
    }
  };
  walk(schema, "");
}

}  // namespace
}  // namespace valvesim
