// Model-aided navigation checks its model on the DVL innovations (EkfSlam::model_trusted;
// docs/architecture.md, Navigation). In the full simulation: a dead thruster the controller is
// not told of makes the filter fall back to constant velocity, soon after the thruster dies; the
// nominal episode and the paper's pushes keep the model all along (the check waits while the
// jaws hold the valve, when the vehicle is tied to the panel).
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "app/episodes.hpp"
#include "sim/simulation.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

Scenario Load(const char* file, std::vector<std::string> overrides) {
  LoadOptions load;
  load.data_dir = testing::SourceDir();
  load.overrides = std::move(overrides);
  load.overrides.push_back("camera/mode=\"model\"");
  load.overrides.push_back("navigation/model_aided=true");
  load.overrides.push_back("navigation/attitude_time_constant_s=1");
  return LoadSimulatedScenario(testing::SourceDir() / "scenarios" / file, load);
}

// Runs seeds 1..n; the time of each run's fall-back (negative: none).
std::vector<double> FallBackTimes(const Scenario& base, int n) {
  std::ostringstream log;
  ModelSource source;
  const DmpModel model = ObtainModel(base, log, &source);
  std::vector<double> t_s;
  for (int seed = 1; seed <= n; ++seed) {
    Scenario s = base;
    s.seed = static_cast<std::uint64_t>(seed);
    Simulation sim(s, {.mode = EpisodeSpec::Mode::kReproduce, .model = &model}, {});
    const RunSummary& r = sim.Run();
    const auto& fault = sim.navigator().ekf().model_fault();
    EXPECT_EQ(r.nav_model_fault_s.has_value(), fault.has_value());
    if (fault) {
      EXPECT_DOUBLE_EQ(*r.nav_model_fault_s, fault->t_s);
    }
    t_s.push_back(fault ? fault->t_s : -1.0);
    std::printf("seed %d: %s, fall-back %s%.1f s\n", seed, r.outcome.c_str(),
                fault ? "at " : "none ", fault ? fault->t_s : 0.0);
  }
  return t_s;
}

TEST(ModelCheck, ADeadThrusterTheControllerIsNotToldOfEndsTheTrustInTheModel) {
  // The port surge thruster dies at 15 s (thruster_failures): the model's acceleration is then
  // wrong by what that thruster was told to give, surge and the yaw moment's share.
  const Scenario s = Load("suite/thruster_failure.json", {});
  ASSERT_EQ(s.thruster_failures.size(), 1u);
  const double failed_s = s.thruster_failures[0].start_s;
  for (const double t : FallBackTimes(s, 3)) {
    EXPECT_GT(t, failed_s);
    EXPECT_LT(t, failed_s + 20.0);
  }
}

TEST(ModelCheck, TheNominalEpisodeAndThePapersPushesKeepTheModel) {
  for (const double t : FallBackTimes(Load("nominal.json", {}), 3)) EXPECT_LT(t, 0.0);
  for (const double t : FallBackTimes(Load("perturbed.json", {}), 2)) EXPECT_LT(t, 0.0);
}

}  // namespace
}  // namespace valvesim
