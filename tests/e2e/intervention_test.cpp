// End to end: learn from demonstration files, reproduce closed loop in the full simulation
// (physics, sensors, EKF-SLAM, perception, hierarchical controller), grasp and turn the valve.
// The acceptance thresholds of the task: the grasp within the gripper's tolerances, the valve
// turned by task.turn_deg, the reproduction close to the demonstrations' mean.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "scenarios/scenario_io.hpp"
#include "synthetic_demos.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using testing::ReadFile;
using testing::TempDir;

class InterventionTest : public ::testing::Test {
 protected:
  // Writes demonstrations for the scenario `json` (with its overrides) and a scenario that
  // uses them; runs it; returns metrics.json.
  Json RunWithDemos(const std::string& base_json, const std::string& name) {
    LoadOptions load;
    load.data_dir = testing::SourceDir();
    const auto base = dir_.Write(name + "_base.json", base_json);
    const Scenario s = LoadScenarioFile(base, load);
    const auto files = testing::WriteSyntheticDemos(s, dir_.path());
    Json j = Json::parse(base_json);
    j["demonstrations"]["files"] = files;
    const auto scenario = dir_.Write(name + ".json", j.dump());
    RunOptions o;
    o.scenario = scenario;
    o.out_dir = dir_ / name;
    o.progress = false;
    std::ostringstream out;
    exit_code_ = RunCommand(o, out);
    return Json::parse(ReadFile(dir_ / name / "metrics.json"));
  }

  static void ExpectTurned(const Json& m, const Scenario& defaults, double max_rms_m = 0.03) {
    EXPECT_EQ(m["outcome"], "turned") << m.dump(2);
    EXPECT_TRUE(m["success"].get<bool>());
    EXPECT_LE(m["grasp_position_error_m"].get<double>(), defaults.task.grasp_position_tolerance_m);
    EXPECT_LE(m["grasp_orientation_error_deg"].get<double>(),
              defaults.task.grasp_angle_tolerance_deg);
    EXPECT_NEAR(m["valve_turned_deg"].get<double>(), defaults.task.turn_deg,
                defaults.task.turn_tolerance_deg);
    EXPECT_LT(m["rms_to_demo_mean_m"].get<double>(), max_rms_m);
    EXPECT_LT(m["max_contact_impulse_Ns"].get<double>(), defaults.task.collision_impulse_Ns);
  }

  TempDir dir_;
  int exit_code_ = -1;
};

TEST_F(InterventionTest, NominalWithTheDetectionModelTurnsTheValve) {
  const Json m =
      RunWithDemos(R"({"camera": {"mode": "model"}, "sim": {"duration_s": 60}})", "nominal");
  EXPECT_EQ(exit_code_, 0);
  ExpectTurned(m, Scenario{});
  EXPECT_EQ(m["perception"], "model");
  EXPECT_LT(m["nav_position_rms_m"].get<double>(), 0.03);
  EXPECT_GT(m["detection_rate"].get<double>(), 0.9);
}

// Model-aided navigation with the attitude filter (opt-in: navigation.model_aided,
// navigation.attitude_time_constant_s; docs/architecture.md, Navigation): the filter predicts with
// the commanded force and estimates the loads it does not know, so the vehicle keeps station on a
// smoother velocity and E, whose approach the 4-DoF arm takes from where the vehicle is, moves
// less while the jaws close.
TEST_F(InterventionTest, ModelAidedNavigationTurnsTheValve) {
  const Json m = RunWithDemos(
      R"({"camera": {"mode": "model"}, "sim": {"duration_s": 60},
          "navigation": {"model_aided": true, "attitude_time_constant_s": 1.0}})",
      "model_aided");
  EXPECT_EQ(exit_code_, 0);
  ExpectTurned(m, Scenario{});
  EXPECT_LT(m["nav_position_rms_m"].get<double>(), 0.03);
  EXPECT_GT(m["detection_rate"].get<double>(), 0.9);
}

// The paper's two pushes with model aiding, which its vehicle model does not foresee: the DVL
// innovation crosses the maneuver gate and the estimate follows each push
// (EkfSlam::AdaptToManeuver; ekf_disturbance_test has the filter alone).
TEST_F(InterventionTest, ThePapersTwoPushesAreOvercomeWithModelAidedNavigation) {
  const Json m = RunWithDemos(R"({"camera": {"mode": "model"}, "sim": {"duration_s": 60},
    "navigation": {"model_aided": true, "attitude_time_constant_s": 1.0},
    "perturbations": [
      {"type": "force", "start_s": 10.0, "duration_s": 2.0, "force_N": [0.0, 50.0, 0.0]},
      {"type": "force", "start_s": 19.0, "duration_s": 1.5, "force_N": [-40.0, 0.0, 0.0]}]})",
                              "perturbed_model_aided");
  ExpectTurned(m, Scenario{}, /*max_rms_m=*/0.06);
  EXPECT_GT(m["vehicle_excursion_m"].get<double>(), 0.02);
}

TEST_F(InterventionTest, ThePapersTwoPushesAreOvercome) {
  const Json m = RunWithDemos(R"({"camera": {"mode": "model"}, "sim": {"duration_s": 60},
    "perturbations": [
      {"type": "force", "start_s": 10.0, "duration_s": 2.0, "force_N": [0.0, 50.0, 0.0]},
      {"type": "force", "start_s": 19.0, "duration_s": 1.5, "force_N": [-40.0, 0.0, 0.0]}]})",
                              "perturbed");
  ExpectTurned(m, Scenario{}, /*max_rms_m=*/0.06);  // the pushes show in the path, as in Fig. 14
  EXPECT_GT(m["vehicle_excursion_m"].get<double>(), 0.02);
}

TEST_F(InterventionTest, RenderedCameraAndVisionTurnTheValve) {
  const Json m =
      RunWithDemos(R"({"camera": {"mode": "render"}, "sim": {"duration_s": 60}})", "rendered");
  ExpectTurned(m, Scenario{});
  EXPECT_EQ(m["perception"], "render");
  EXPECT_GT(m["detection_rate"].get<double>(), 0.5);
  EXPECT_LT(m["nav_position_rms_m"].get<double>(), 0.03);
}

TEST_F(InterventionTest, AStiffValveIsTurnedByTurnDegMeasuredOnTheValve) {
  // Twice the breakaway torque: the vehicle rolls more under the reaction, the wrist must go
  // farther; the turn is closed on the valve, so the valve still ends within a degree.
  const Json m = RunWithDemos(R"({"camera": {"mode": "model"}, "sim": {"duration_s": 60},
    "panel": {"valves": [{"position_P_m": [-0.25, -0.125]},
                         {"position_P_m": [0.0, -0.125], "breakaway_torque_Nm": 3.0},
                         {"position_P_m": [0.0, 0.125]}, {"position_P_m": [0.25, -0.125]}]}})",
                              "stiff");
  ExpectTurned(m, Scenario{});
  EXPECT_NEAR(m["valve_turned_deg"].get<double>(), Scenario{}.task.turn_deg, 1.0);
}

// The panel out of sight for 16 s mid-approach: the valve's uncertainty relative to the vehicle
// grows past task.reach_max_valve_std_m (2 cm here: ~7 s without the camera), the reach pauses
// (vehicle and arm hold, the DMP waits) and resumes once the panel is seen again; the valve is
// turned.
TEST_F(InterventionTest, AReachPausesWhileThePanelIsLongOutOfSightAndResumes) {
  const Json m = RunWithDemos(R"({"camera": {"mode": "model"}, "sim": {"duration_s": 120},
    "task": {"reach_max_valve_std_m": 0.02},
    "camera_occlusions": [{"start_s": 10.0, "duration_s": 16.0}]})",
                              "long_occlusion");
  ExpectTurned(m, Scenario{});
  const std::string events = ReadFile(dir_ / "long_occlusion" / "events.jsonl");
  const auto paused = events.find("\"reach_paused\"");
  const auto resumed = events.find("\"reach_resumed\"");
  ASSERT_NE(paused, std::string::npos) << events;
  ASSERT_NE(resumed, std::string::npos) << events;
  EXPECT_LT(paused, resumed);
  EXPECT_LT(events.find("\"camera_occlusion_start\""), paused);
}

// A panel that is never seen again: the reach pauses and, after task.wait_for_valve_timeout_s,
// the episode ends lost_valve instead of closing the jaws on a dead-reckoned guess.
TEST_F(InterventionTest, APanelNeverSeenAgainEndsLostValve) {
  const Json m = RunWithDemos(R"({"camera": {"mode": "model"}, "sim": {"duration_s": 120},
    "task": {"reach_max_valve_std_m": 0.02},
    "camera_occlusions": [{"start_s": 10.0, "duration_s": 200.0}]})",
                              "lost_for_good");
  EXPECT_EQ(m["outcome"], "lost_valve") << m.dump(2);
  EXPECT_NE(m["reason"].get<std::string>().find("uncertain"), std::string::npos);
  EXPECT_TRUE(m["time_to_grasp_s"].is_null());
}

TEST_F(InterventionTest, AStartTouchingThePanelIsABadScenario) {
  const auto file = dir_.Write("touching.json", R"({"camera": {"mode": "model"},
    "vehicle": {"initial_position_W_m": [0.3, 0.0, 5.0]}})");
  RunOptions o;
  o.scenario = file;
  o.out_dir = dir_ / "touching";
  o.progress = false;
  std::ostringstream out;
  try {
    RunCommand(o, out);
    FAIL() << "a start in contact must be refused";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/vehicle/initial_position_W_m"), std::string::npos) << what;
    EXPECT_NE(what.find("touches panel"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "touching" / "metrics.json"));
}

// A start free of contact but with the arm's ready pose beside the panel and past its face
// (0.22 m nearer than nominal, 0.24 m aside): until the panel is first seen, the vehicle backs
// away from its charted face instead of turning toward it (the turn swung the forearm into the
// panel's side, 0.5 N s), and no part comes nearer the face than at the start.
TEST_F(InterventionTest, ASearchFromBesideThePanelBacksOffBeforeItTurns) {
  const std::string start = R"({"camera": {"mode": "model"}, "sim": {"duration_s": DURATION},
    "vehicle": {"initial_position_W_m": [0.2213, 0.2408, 5.1141],
                "initial_rpy_deg": [0.0, 0.0, 5.33]}})";
  auto with = [&](const char* duration) {
    std::string j = start;
    j.replace(j.find("DURATION"), 8, duration);
    return j;
  };
  const Json at_start = RunWithDemos(with("0.002"), "beside_t0");
  const Json m = RunWithDemos(with("90"), "beside");
  EXPECT_EQ(exit_code_, 0);
  // From 0.33 m off the demonstrations' start the path cannot follow their mean: no bound on it.
  ExpectTurned(m, Scenario{}, /*max_rms_m=*/std::numeric_limits<double>::infinity());
  const double start_m = at_start["min_face_clearance_m"].get<double>();
  EXPECT_LT(start_m, 0.0) << "the arm starts past the face plane";
  EXPECT_GE(m["min_face_clearance_m"].get<double>(), start_m - 1e-3);
  EXPECT_EQ(m["max_contact_impulse_Ns"].get<double>(), 0.0);
}

// Times of the events of one type in a run's events.jsonl.
std::vector<double> EventTimes(const std::filesystem::path& run, const std::string& type,
                               const std::string& phase = "") {
  std::vector<double> t_s;
  std::istringstream lines(ReadFile(run / "events.jsonl"));
  for (std::string line; std::getline(lines, line);) {
    const Json e = Json::parse(line);
    if (e["type"] == type && (phase.empty() || e.value("phase", "") == phase)) {
      t_s.push_back(e["t_s"].get<double>());
    }
  }
  return t_s;
}

// A push while the jaws close knocks E off the bar: the grasp fails, and the retry re-approaches
// with the learned movement's end (from where the demonstrations were as far out as the
// retreat goes) instead of replaying it whole, so it has time to turn the valve.
TEST_F(InterventionTest, AGraspKnockedOffTheBarIsRetriedWithTheLearnedMovementsEnd) {
  const std::string base = R"({"camera": {"mode": "model"}, "sim": {"duration_s": 120})";
  RunWithDemos(base + "}", "calm");
  const std::vector<double> close_s = EventTimes(dir_ / "calm", "gripper_close");
  ASSERT_EQ(close_s.size(), 1u);
  const double push_s = close_s[0] + 0.3;
  const std::string push = R"(, "perturbations": [{"type": "impulse", "frame": "world",
      "impulse_Ns": [0.0, 40.0, 0.0], "start_s": )" +
                           std::to_string(push_s) + "}]}";
  const Json m = RunWithDemos(base + push, "pushed");
  ExpectTurned(m, Scenario{}, /*max_rms_m=*/std::numeric_limits<double>::infinity());
  const std::vector<double> retreat_s = EventTimes(dir_ / "pushed", "task_phase", "retreat");
  const std::vector<double> reach_s = EventTimes(dir_ / "pushed", "task_phase", "reach");
  const std::vector<double> grasp_s = EventTimes(dir_ / "pushed", "task_phase", "grasp");
  ASSERT_EQ(retreat_s.size(), 1u) << "the first grasp should have failed";
  ASSERT_EQ(grasp_s.size(), 2u);
  ASSERT_EQ(reach_s.size(), 2u);
  // The first approach took the whole learned movement (and the settle before closing); the
  // re-approach, its end: replaying it whole would take at least as long again.
  const double first_s = grasp_s[0] - reach_s[0];
  const double again_s = grasp_s[1] - reach_s[1];
  std::printf("[ retry ] first approach %.1f s, re-approach %.1f s\n", first_s, again_s);
  EXPECT_LT(again_s, 0.75 * first_s);
}

TEST_F(InterventionTest, WithoutACameraTheValveIsNeverFound) {
  const Json m = RunWithDemos(R"({"camera": {"mode": "off"}, "sim": {"duration_s": 30},
                                  "task": {"wait_for_valve_timeout_s": 5}})",
                              "blind");
  EXPECT_EQ(exit_code_, 1);
  EXPECT_EQ(m["outcome"], "lost_valve");
  EXPECT_FALSE(m["success"].get<bool>());
  EXPECT_TRUE(m["detection_rate"].is_null());
}

}  // namespace
}  // namespace valvesim
