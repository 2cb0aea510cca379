// run --bag (app/bag_export.hpp) read back with python3-rosbag, ROS's own reader: the topics,
// their types and counts, and their values against trajectory.csv and events.jsonl; the same
// bytes for the same seed; demos-from-bag (app/bag_commands.hpp) on that bag gives the
// trajectory's pose of E in V; bags of the shipped demonstrations learn their CSVs' model; bad
// bags and topics are usage errors that write nothing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

#include "app/bag_commands.hpp"
#include "app/commands.hpp"
#include "app/rosbag/bag_io.hpp"
#include "core/dmp.hpp"
#include "core/frames.hpp"
#include "scenarios/demonstration_io.hpp"
#include "scenarios/scenario_io.hpp"
#include "synthetic_demos.hpp"
#include "test_support.hpp"

namespace valvesim {
namespace {

using ::testing::HasSubstr;
using testing::ReadFile;
using testing::TempDir;

// What python3-rosbag reads in a bag, as JSON: per topic its type, count and messages' fields.
constexpr const char* kDumpBag = R"(
import json, sys, rosbag
bag = rosbag.Bag(sys.argv[1])
out = {"topics": {k: [v.msg_type, v.message_count]
                  for k, v in bag.get_type_and_topic_info().topics.items()}}
def pose(m): return [m.header.stamp.to_sec(), m.header.frame_id, m.pose.position.x,
                     m.pose.position.y, m.pose.position.z, m.pose.orientation.x,
                     m.pose.orientation.y, m.pose.orientation.z, m.pose.orientation.w]
for topic, m, t in bag.read_messages():
    if topic in ("/vehicle/pose", "/vehicle/pose_est", "/end_effector/pose",
                 "/end_effector/pose_desired", "/panel/pose_est"): v = pose(m)
    elif topic == "/thrusters": v = [m.header.stamp.to_sec(), list(m.name), list(m.effort),
                                     len(m.position)]
    elif topic == "/tf": v = [[x.header.frame_id, x.child_frame_id] for x in m.transforms]
    elif topic == "/joint_states": v = [list(m.name), list(m.position)]
    elif topic == "/events": v = m.data
    elif topic == "/camera/image_raw": v = [m.header.stamp.to_sec(), m.width, m.height,
                                            m.encoding, m.step, len(m.data)]
    elif topic == "/camera/camera_info": v = list(m.K)
    out.setdefault(topic, []).append(v)
print(json.dumps(out))
)";

struct Trajectory {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
};

Trajectory ReadTrajectory(const std::filesystem::path& file) {
  Trajectory t;
  std::istringstream in(ReadFile(file));
  std::string line, cell;
  std::getline(in, line);
  std::istringstream header(line);
  for (std::size_t k = 0; std::getline(header, cell, ','); ++k) t.column[cell] = k;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    t.rows.emplace_back();
    while (std::getline(row, cell, ','))
      t.rows.back().push_back(std::strtod(cell.c_str(), nullptr));
  }
  return t;
}

// Three seconds of the rendered loop (10 Hz camera and log), exported twice with the same seed.
class BagExportRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    const auto scenario = testing::WriteScenarioWithSyntheticDemos(
        dir_->path(), "bag.json", R"({"name": "bag", "seed": 5, "sim": {"duration_s": 3.0}})", 2,
        testing::SourceDir());
    for (const char* out : {"a", "b"}) {
      RunOptions run;
      run.scenario = scenario;
      run.out_dir = *dir_ / out;
      run.bag = *dir_ / (std::string(out) + ".bag");
      run.progress = false;
      std::ostringstream sink;
      RunCommand(run, sink);
    }
    const auto script = dir_->Write("dump_bag.py", kDumpBag);
    const std::string cmd =
        "/usr/bin/python3 " + script.string() + " " + (*dir_ / "a.bag").string();
    FILE* pipe = ::popen(cmd.c_str(), "r");
    std::string text;
    char buf[65536];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) text.append(buf, n);
    ::pclose(pipe);
    dump_ = std::make_unique<Json>(Json::parse(text));
  }
  static void TearDownTestSuite() {
    dump_.reset();
    dir_.reset();
  }
  static std::unique_ptr<TempDir> dir_;
  static std::unique_ptr<Json> dump_;
};
std::unique_ptr<TempDir> BagExportRun::dir_;
std::unique_ptr<Json> BagExportRun::dump_;

TEST_F(BagExportRun, HasEveryTopicOncePerLogRowAndCameraFrame) {
  const Trajectory tr = ReadTrajectory(*dir_ / "a" / "trajectory.csv");
  const Json rows = tr.rows.size();
  ASSERT_EQ(tr.rows.size(), 31u);  // 0, 0.1, ..., 3.0 s
  const Json& topics = dump_->at("topics");
  EXPECT_EQ(topics.at("/tf"), Json({"tf2_msgs/TFMessage", rows}));
  EXPECT_EQ(topics.at("/vehicle/pose"), Json({"geometry_msgs/PoseStamped", rows}));
  EXPECT_EQ(topics.at("/vehicle/pose_est"), Json({"geometry_msgs/PoseStamped", rows}));
  EXPECT_EQ(topics.at("/end_effector/pose"), Json({"geometry_msgs/PoseStamped", rows}));
  EXPECT_EQ(topics.at("/joint_states"), Json({"sensor_msgs/JointState", rows}));
  EXPECT_EQ(topics.at("/camera/image_raw"), Json({"sensor_msgs/Image", 31}));
  EXPECT_EQ(topics.at("/camera/camera_info"), Json({"sensor_msgs/CameraInfo", 31}));
  EXPECT_EQ(topics.at("/thrusters"), Json({"sensor_msgs/JointState", rows}));
  // The desired pose while the reach has one, the panel's estimate once navigation has it.
  std::size_t desired = 0, panel = 0;
  for (std::size_t k = 0; k < tr.rows.size(); ++k) {
    desired += std::isfinite(tr.at(k, "x_VE_V_des_m"));
    panel += std::isfinite(tr.at(k, "x_WP_est_m"));
  }
  ASSERT_GT(desired, 0u);
  ASSERT_GT(panel, 0u);
  EXPECT_EQ(topics.at("/end_effector/pose_desired"), Json({"geometry_msgs/PoseStamped", desired}));
  EXPECT_EQ(topics.at("/panel/pose_est"), Json({"geometry_msgs/PoseStamped", panel}));
  EXPECT_EQ(topics.size(), 11u);
  EXPECT_EQ(dump_->at("/tf").at(0),
            Json::parse(R"([["W", "B"], ["W", "P"], ["P", "V"], ["V", "E"], ["B", "C"]])"));
}

TEST_F(BagExportRun, PosesAndJointsAreTheTrajectorysAtItsSimulatedTimes) {
  const Trajectory tr = ReadTrajectory(*dir_ / "a" / "trajectory.csv");
  for (std::size_t k = 0; k < tr.rows.size(); ++k) {
    const Json& vehicle = dump_->at("/vehicle/pose").at(k);
    EXPECT_NEAR(vehicle[0].get<double>(), tr.at(k, "t_s"), 1e-9);
    EXPECT_EQ(vehicle[1], "W");
    EXPECT_DOUBLE_EQ(vehicle[2].get<double>(), tr.at(k, "x_WB_m"));
    EXPECT_DOUBLE_EQ(vehicle[4].get<double>(), tr.at(k, "z_WB_m"));
    const Json& estimate = dump_->at("/vehicle/pose_est").at(k);
    EXPECT_DOUBLE_EQ(estimate[3].get<double>(), tr.at(k, "y_WB_est_m"));
    // A rotation about z alone: q = (0, 0, sin(yaw / 2), cos(yaw / 2)).
    const double yaw = 2.0 * std::atan2(estimate[7].get<double>(), estimate[8].get<double>());
    EXPECT_NEAR(std::remainder(yaw - tr.at(k, "yaw_WB_est_rad"), 2 * kPi), 0.0, 1e-12);
    const Json& ee = dump_->at("/end_effector/pose").at(k);
    EXPECT_EQ(ee[1], "V");
    EXPECT_DOUBLE_EQ(ee[2].get<double>(), tr.at(k, "x_VE_V_m"));
    EXPECT_DOUBLE_EQ(ee[3].get<double>(), tr.at(k, "y_VE_V_m"));
    const Json& joints = dump_->at("/joint_states").at(k);
    EXPECT_EQ(joints[0], Json({"slew", "elevation", "elbow", "roll"}));
    EXPECT_DOUBLE_EQ(joints[1][2].get<double>(), tr.at(k, "q_elbow_rad"));
    const Json& thrusters = dump_->at("/thrusters").at(k);
    EXPECT_NEAR(thrusters[0].get<double>(), tr.at(k, "t_s"), 1e-9);
    EXPECT_EQ(thrusters[1].size(), 5u);
    EXPECT_EQ(thrusters[1][4], "sway");
    EXPECT_DOUBLE_EQ(thrusters[2][4].get<double>(), tr.at(k, "thrust_sway_N"));
    EXPECT_DOUBLE_EQ(thrusters[2][0].get<double>(), tr.at(k, "thrust_surge_port_N"));
    EXPECT_EQ(thrusters[3], 0);  // efforts only
  }
  // The desired pose on the rows that have one, in order.
  std::size_t d = 0;
  for (std::size_t k = 0; k < tr.rows.size(); ++k) {
    if (!std::isfinite(tr.at(k, "x_VE_V_des_m"))) continue;
    const Json& desired = dump_->at("/end_effector/pose_desired").at(d++);
    EXPECT_NEAR(desired[0].get<double>(), tr.at(k, "t_s"), 1e-9);
    EXPECT_EQ(desired[1], "V");
    EXPECT_DOUBLE_EQ(desired[2].get<double>(), tr.at(k, "x_VE_V_des_m"));
    EXPECT_DOUBLE_EQ(desired[4].get<double>(), tr.at(k, "z_VE_V_des_m"));
  }
  const Json& panel = dump_->at("/panel/pose_est").back();
  EXPECT_EQ(panel[1], "W");
  EXPECT_DOUBLE_EQ(panel[2].get<double>(), tr.rows.back()[tr.column.at("x_WP_est_m")]);
}

TEST_F(BagExportRun, CameraAndEventsAreTheRunsOwn) {
  const Json& image = dump_->at("/camera/image_raw").at(20);
  EXPECT_NEAR(image[0].get<double>(), 2.0, 1e-9);  // camera ticks at 0, 0.1, ... s
  EXPECT_EQ(image, Json({image[0], 640, 480, "bgr8", 1920, 640 * 480 * 3}));
  EXPECT_EQ(dump_->at("/camera/camera_info").at(0),
            Json({515.97, 0.0, 320.0, 0.0, 514.68, 240.0, 0.0, 0.0, 1.0}));
  std::istringstream events(ReadFile(*dir_ / "a" / "events.jsonl"));
  std::size_t k = 0;
  for (std::string line; std::getline(events, line); ++k) {
    EXPECT_EQ(dump_->at("/events").at(k), line);
  }
  EXPECT_GT(k, 2u);
  EXPECT_EQ(dump_->at("/events").size(), k);
}

TEST_F(BagExportRun, TheSameSeedWritesTheSameBytes) {
  const std::string a = ReadFile(*dir_ / "a.bag");
  EXPECT_GT(a.size(), 30u * 640u * 480u * 3u);
  EXPECT_EQ(a, ReadFile(*dir_ / "b.bag"));
}

TEST_F(BagExportRun, DemosFromBagGivesTheTrajectorysPoseOfEInV) {
  std::ostringstream out;
  DemosFromBagOptions options;
  options.bags = {*dir_ / "a.bag", *dir_ / "b.bag"};
  options.out_dir = *dir_ / "demos";
  EXPECT_EQ(DemosFromBagCommand(options, out), kExitSuccess);
  EXPECT_THAT(out.str(), HasSubstr("demo_01.csv: 31 poses over 3 s"));
  const Demonstration d = ReadDemonstrationCsv(*dir_ / "demos" / "demo_00.csv");
  EXPECT_NE(ReadFile(*dir_ / "demos" / "demo_00.csv").find(kDemonstrationCsvHeader),
            std::string::npos);
  const Trajectory tr = ReadTrajectory(*dir_ / "a" / "trajectory.csv");
  ASSERT_EQ(d.size(), tr.rows.size());
  for (std::size_t k = 0; k < d.size(); ++k) {
    EXPECT_NEAR(d.t_s[k], tr.at(k, "t_s"), 1e-9);
    EXPECT_DOUBLE_EQ(d.p_VE_V_m[k].z(), tr.at(k, "z_VE_V_m"));
    const Vec3 rpy(tr.at(k, "roll_VE_rad"), tr.at(k, "pitch_VE_rad"), tr.at(k, "yaw_VE_rad"));
    EXPECT_LT((RotationFromRpy(d.rpy_VE_rad[k]) - RotationFromRpy(rpy)).norm(), 1e-12) << k;
  }
}

std::string UsageErrorOf(const DemosFromBagOptions& options) {
  std::ostringstream out;
  try {
    DemosFromBagCommand(options, out);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "no error";
}

TEST_F(BagExportRun, DemosFromBagRefusesWhatIsNoDemonstrationAndWritesNothing) {
  DemosFromBagOptions options;
  options.out_dir = *dir_ / "refused";
  options.bags = {*dir_ / "a.bag"};
  options.topic = "/gripper/pose";
  EXPECT_THAT(UsageErrorOf(options), HasSubstr("a.bag: no topic /gripper/pose in it (it has "));
  EXPECT_THAT(UsageErrorOf(options), HasSubstr("/end_effector/pose (geometry_msgs/PoseStamped)"));
  options.topic = "/joint_states";
  EXPECT_THAT(UsageErrorOf(options), HasSubstr("holds sensor_msgs/JointState, not geometry_msgs"));
  options.topic = "/vehicle/pose";
  EXPECT_THAT(UsageErrorOf(options), HasSubstr("has a pose in frame \"W\" at t = 0.000000 s"));
  options.topic = "/end_effector/pose";
  options.bags = {*dir_ / "a.bag", dir_->Write("not.bag", "#ROSBAG V2.0\nnothing")};
  EXPECT_THAT(UsageErrorOf(options), HasSubstr("not.bag: "));
  options.bags = {*dir_ / "missing.bag"};
  EXPECT_THAT(UsageErrorOf(options), HasSubstr("missing.bag: "));
  EXPECT_FALSE(std::filesystem::exists(options.out_dir));
}

TEST(BagExport, ABagInsideTheOutputFolderIsAUsageError) {
  TempDir dir;
  RunOptions run;
  run.out_dir = dir / "out";
  run.bag = dir / "out" / "run.bag";
  run.progress = false;
  std::ostringstream sink;
  try {
    RunCommand(run, sink);
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is inside the output folder"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

// A lab's teleoperation recorded in bags (E in V on a PoseStamped topic of its own): the shipped
// demonstrations written so, demos-from-bag gives back demonstrations that learn the model their
// CSVs learn (the angles through quaternions and back: equal to round-off).
TEST(BagDemonstrations, BagsOfTheShippedDemonstrationsLearnTheModelTheirCsvsLearn) {
  TempDir dir;
  std::vector<Demonstration> from_csv, from_bag;
  DemosFromBagOptions options;
  options.topic = "/teleop/ee_in_valve";
  options.out_dir = dir / "demos";
  for (int k = 0; k < 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "demo_%02d.csv", k);
    const Demonstration d = ReadDemonstrationCsv(testing::SourceDir() / "scenarios/demos" / name);
    from_csv.push_back(d);
    const auto bag_file = dir / (std::string(name) + ".bag");
    bag::Writer writer(bag_file.string());
    for (std::size_t i = 0; i < d.size(); ++i) {
      const Eigen::Quaterniond q(RotationFromRpy(d.rpy_VE_rad[i]));
      const Vec3& p = d.p_VE_V_m[i];
      writer.Pose(options.topic, d.t_s[i],
                  {.parent = "V",
                   .child = "E",
                   .p_m = {p.x(), p.y(), p.z()},
                   .q_xyzw = {q.x(), q.y(), q.z(), q.w()}});
    }
    writer.Close();
    options.bags.push_back(bag_file);
  }
  std::ostringstream out;
  ASSERT_EQ(DemosFromBagCommand(options, out), kExitSuccess) << out.str();
  for (int k = 0; k < 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "demo_%02d.csv", k);
    from_bag.push_back(ReadDemonstrationCsv(dir / "demos" / name));
    ASSERT_EQ(from_bag.back().size(), from_csv[k].size()) << name;
  }
  const DmpParams params = Scenario{}.dmp;
  const DmpModel a = LearnDmp(from_csv, params);
  const DmpModel b = LearnDmp(from_bag, params);
  EXPECT_DOUBLE_EQ(a.duration_s, b.duration_s);
  EXPECT_LT((a.start - b.start).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.goal - b.goal).cwiseAbs().maxCoeff(), 1e-9);
  ASSERT_EQ(a.attractors.size(), b.attractors.size());
  for (std::size_t i = 0; i < a.attractors.size(); ++i) {
    EXPECT_LT((a.attractors[i] - b.attractors[i]).cwiseAbs().maxCoeff(), 1e-7) << i;
    EXPECT_LT((a.stiffness[i] - b.stiffness[i]).cwiseAbs().maxCoeff(),
              1e-7 * a.stiffness[i].cwiseAbs().maxCoeff())
        << i;
  }
}

}  // namespace
}  // namespace valvesim
