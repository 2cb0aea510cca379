// `valvesim rollout` through RolloutCommand: the file it writes is the model's reproduction as
// a demonstration file, from the start or pose asked for; bad options are refused whole.
#include "app/rollout_command.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "app/commands.hpp"
#include "dmp_synthetic_demos.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/dmp_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::TempDir;

class RolloutCommandTest : public ::testing::Test {
 protected:
  RolloutCommandTest() {
    model_ = LearnDmp(testing::SyntheticDemos(), DmpParams{});
    SaveDmpModel(dir_ / "model.json", model_);
  }

  RolloutOptions Options() const {
    RolloutOptions o;
    o.model_file = dir_ / "model.json";
    o.out_file = dir_ / "rollout.csv";
    return o;
  }

  std::string Expect2(const RolloutOptions& o) {
    std::ostringstream out;
    try {
      RolloutCommand(o, out);
    } catch (const UsageError& e) {
      EXPECT_FALSE(std::filesystem::exists(o.out_file));
      return e.what();
    }
    ADD_FAILURE() << "no exception";
    return "";
  }

  TempDir dir_;
  DmpModel model_;
};

TEST_F(RolloutCommandTest, WritesTheReproductionToTwiceTAsADemonstrationFile) {
  std::ostringstream out;
  EXPECT_EQ(RolloutCommand(Options(), out), kExitSuccess);
  const Demonstration d = ReadDemonstrationCsv(dir_ / "rollout.csv");
  const DmpRollout r = Rollout(model_, model_.start, 0.05, 2.0 * model_.duration_s);
  ASSERT_EQ(d.size(), r.t_s.size());
  EXPECT_NEAR(d.t_s.back(), 2.0 * model_.duration_s, 0.05);
  for (std::size_t k = 0; k < d.size(); ++k) {
    EXPECT_EQ(d.t_s[k], r.t_s[k]);
    EXPECT_EQ(d.p_VE_V_m[k], Vec3(r.x[k].head<3>())) << k;
    EXPECT_EQ(d.rpy_VE_rad[k], Vec3(r.x[k].tail<3>())) << k;
  }
  EXPECT_THAT(testing::ReadFile(dir_ / "rollout.csv"),
              HasSubstr("# source: rollout of " + (dir_ / "model.json").string()));
  EXPECT_THAT(out.str(), HasSubstr("checks            ok"));
  EXPECT_THAT(out.str(), HasSubstr(std::to_string(d.size()) + " samples over "));
}

TEST_F(RolloutCommandTest, FromAPoseForADurationAtAStep) {
  RolloutOptions o = Options();
  o.from = "0.3, -0.1,-0.4,0.2,-0.2,3.0";
  o.duration_s = 10.0;
  o.dt_s = 0.1;
  std::ostringstream out;
  RolloutCommand(o, out);
  const Demonstration d = ReadDemonstrationCsv(o.out_file);
  EXPECT_EQ(d.size(), 101u);
  EXPECT_EQ(d.p_VE_V_m.front(), Vec3(0.3, -0.1, -0.4));
  EXPECT_EQ(d.rpy_VE_rad.front(), Vec3(0.2, -0.2, 3.0));
  Vec6 x0;
  x0 << 0.3, -0.1, -0.4, 0.2, -0.2, 3.0;
  EXPECT_EQ(d.p_VE_V_m.back(), Vec3(Rollout(model_, x0, 0.1, 10.0).x.back().head<3>()));
}

TEST_F(RolloutCommandTest, BadOptionsAreRefusedAndWriteNothing) {
  RolloutOptions o = Options();
  o.from = "1,2,3";
  EXPECT_THAT(Expect2(o), HasSubstr("rollout: --from expects 6 numbers x,y,z,roll,pitch,yaw (m, "
                                    "rad) separated by commas, got \"1,2,3\""));
  o.from = "1,2,3,4,5,x";
  EXPECT_THAT(Expect2(o), HasSubstr("got \"1,2,3,4,5,x\""));
  o.from = "1,2,3,4,5,6,7";
  EXPECT_THAT(Expect2(o), HasSubstr("--from expects 6 numbers"));
  o = Options();
  o.dt_s = 0.0;
  EXPECT_THAT(Expect2(o), HasSubstr("rollout: --dt must be a number > 0 (s)"));
  o = Options();
  o.duration_s = -1.0;
  EXPECT_THAT(Expect2(o), HasSubstr("rollout: --duration must be a number > 0 (s)"));
  o.duration_s = 1e9;
  EXPECT_THAT(Expect2(o), HasSubstr("more than 10^7 samples"));
  o = Options();
  o.out_file = dir_ / "absent" / "r.csv";
  EXPECT_THAT(Expect2(o),
              HasSubstr("the folder " + (dir_ / "absent").string() + " does not exist"));
  o = Options();
  o.model_file = dir_.Write("bad.json", "{\"format\": \"valvesim-dmp\", \"version\": 2}");
  EXPECT_THROW(
      {
        std::ostringstream out;
        RolloutCommand(o, out);
      },
      ScenarioError);
  EXPECT_FALSE(std::filesystem::exists(o.out_file));
}

}  // namespace
}  // namespace valvesim
