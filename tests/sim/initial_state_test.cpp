// The physics check of a scenario's initial state: a robot in contact with the panel at t = 0
// is reported (by part), a free start is not.
#include "sim/initial_state.hpp"

#include <gtest/gtest.h>

#include "sim/world.hpp"

namespace valvesim {
namespace {

TEST(InitialState, TheDefaultHoverIsFreeOfContact) {
  EXPECT_TRUE(InitialStateIssues(Scenario{}).empty());
}

TEST(InitialState, AStartWithTheArmInThePanelNamesTheTouchingParts) {
  Scenario s;
  s.vehicle.initial_position_W_m.x() += 0.3;  // 0.97 m from the face: the ready arm reaches in
  const std::vector<ScenarioIssue> issues = InitialStateIssues(s);
  ASSERT_FALSE(issues.empty());
  for (const ScenarioIssue& issue : issues) {
    EXPECT_EQ(issue.path, "/vehicle/initial_position_W_m");
    EXPECT_NE(issue.message.find("touches"), std::string::npos) << issue.message;
    EXPECT_NE(issue.message.find("arm_"), std::string::npos) << issue.message;
  }
  World world(s);
  const std::vector<TouchingPair> pairs = world.TouchingPairs();
  ASSERT_EQ(pairs.size(), issues.size());  // one issue per pair of parts, not per shape
  for (const TouchingPair& p : pairs) EXPECT_GT(p.penetration_m, 0.0);
}

TEST(InitialState, AStartJustClearOfThePanelIsAccepted) {
  Scenario s;
  s.vehicle.initial_position_W_m.x() -= 0.25;  // farther away
  EXPECT_TRUE(InitialStateIssues(s).empty());
}

}  // namespace
}  // namespace valvesim
