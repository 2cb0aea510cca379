// The DMP on demonstrations that are not the shipped ones (docs/dmp.md, "Tested on"):
// handwriting-like 2-D shapes of 3-8 s, 6-D manipulation tasks whose orientation crosses +-pi
// or comes within a few degrees of gimbal lock, and demonstrations of 1 to 200 s and of
// millimetres to metres; in both orientation modes and both stiffness modes. The measures are
// taken against the raw demonstrations (dmp_test_metrics.hpp). The bar, for every case: RMS to
// the mean demonstration, end error and the largest deviation from the goal over the 3 T after
// T each within 1% of the movement's size (and of its turn, for the orientation, with 0.1 deg
// for a movement that does not turn); and the learner's own checks pass.
#include <gtest/gtest.h>

#include <cstdio>

#include "core/dmp.hpp"
#include "core/dmp_report.hpp"
#include "dmp_handwriting_demos.hpp"
#include "dmp_task_demos.hpp"
#include "dmp_test_metrics.hpp"

namespace valvesim {
namespace {

using testing::RawMeasures;

struct Mode {
  const char* orientation;
  const char* stiffness;
};
constexpr Mode kModes[] = {
    {"rpy", "learned"}, {"rpy", "scalar"}, {"quaternion", "learned"}, {"quaternion", "scalar"}};

DmpParams ParamsFor(const Mode& mode) {
  DmpParams p;
  p.orientation = mode.orientation;
  p.stiffness = mode.stiffness;
  return p;
}

double StepFor(double T) { return std::min(0.05, T / 200.0); }

// Learns, measures over [0, 4 T], prints one line, and checks the bar. Returns the measures.
RawMeasures LearnAndCheck(const std::string& name, const std::vector<Demonstration>& demos,
                          const Mode& mode, const DmpParams& params) {
  SCOPED_TRACE(name + " " + mode.orientation + "/" + mode.stiffness);
  const DmpModel model = LearnDmp(demos, params);
  const double T = model.duration_s;
  const RawMeasures r = testing::MeasureAgainstDemos(model, demos, StepFor(T), 3.0 * T);
  std::printf(
      "%-22s %-10s %-7s T %7.2f s  size %8.4g m %6.1f deg | rms %.3f%% end %.3f%% "
      "post %.3f%% | rms %.3f deg end %.3f deg post %.3f deg\n",
      name.c_str(), mode.orientation, mode.stiffness, T, r.size_m, r.size_deg,
      100 * r.rms_m / r.size_m, 100 * r.end_m / r.size_m, 100 * r.post_m / r.size_m, r.rms_deg,
      r.end_deg, r.post_deg);
  EXPECT_LE(r.rms_m, 0.01 * r.size_m);
  EXPECT_LE(r.end_m, 0.01 * r.size_m);
  EXPECT_LE(r.post_m, 0.01 * r.size_m);
  // The orientation: 1% of the turn, or for a movement that does not turn (a letter, whose
  // pen orientation is only noise of 0.1 deg) within that noise.
  const double turn_tol_deg = std::max(0.01 * r.size_deg, 0.1);
  EXPECT_LE(r.end_deg, turn_tol_deg);
  EXPECT_LE(r.post_deg, turn_tol_deg);
  const DmpReport report = ReportOnDmp(model, StepFor(T));
  EXPECT_EQ(DmpReportProblem(model, report), "");
  EXPECT_LT(report.condition_number, 10.0);
  return r;
}

RawMeasures LearnAndCheck(const std::string& name, const std::vector<Demonstration>& demos,
                          const Mode& mode) {
  return LearnAndCheck(name, demos, mode, ParamsFor(mode));
}

// The largest angle between two rollouts' orientations, deg.
double LargestAngleDeg(const std::vector<Vec6>& a, const std::vector<Vec6>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    worst = std::max(worst,
                     testing::AngleDeg(testing::PoseRotation(a[k]), testing::PoseRotation(b[k])));
  }
  return worst;
}

TEST(DmpSuites, HandwritingShapesInEveryMode) {
  for (const auto& shape : testing::HandwritingShapes()) {
    const auto demos = testing::HandwritingDemos(shape);
    ASSERT_EQ(demos.size(), 7u);
    for (const Mode& mode : kModes) LearnAndCheck("handwriting " + shape.name, demos, mode);
  }
}

// Tracings of one letter lasting from 2 to 8 s in the same set.
TEST(DmpSuites, DemonstrationsOfDifferentDurationsInOneSet) {
  const auto shape = testing::HandwritingShapes()[0];
  auto demos = testing::HandwritingDemos(shape);
  for (std::size_t m = 0; m < demos.size(); ++m) {
    const double stretch = 0.5 + 1.5 * static_cast<double>(m) / (demos.size() - 1);  // 0.5-2
    for (double& t : demos[m].t_s) t *= stretch;
  }
  for (const Mode& mode : kModes) LearnAndCheck("durations x4 " + shape.name, demos, mode);
}

TEST(DmpSuites, PoseTasksInEveryModeAndTheModesAgree) {
  for (const auto& task : testing::PoseTasks()) {
    const auto demos = testing::PoseTaskDemos(task);
    ASSERT_EQ(demos.size(), 9u);
    for (const char* stiffness : {"learned", "scalar"}) {
      const RawMeasures rpy = LearnAndCheck("task " + task.name, demos, {"rpy", stiffness});
      const RawMeasures quat = LearnAndCheck("task " + task.name, demos, {"quaternion", stiffness});
      const double apart_deg = LargestAngleDeg(rpy.poses, quat.poses);
      std::printf("%-22s rpy vs quaternion (%s): at most %.3f deg apart\n", task.name.c_str(),
                  stiffness, apart_deg);
      if (!task.crosses_pi) {
        EXPECT_LE(apart_deg, 1.0) << task.name << " " << stiffness;
      }
    }
  }
}

// Over the pole: the tilt taken on to 94 deg of pitch. Euler angles flip there (roll and yaw by
// 180 deg, pitch mirrored), which the rpy mode cannot follow (docs/dmp.md); the quaternion
// mode does not notice.
TEST(DmpSuites, QuaternionModePassesOverGimbalLock) {
  testing::PoseTask task = testing::PoseTasks()[2];
  task.name = "over_gimbal_lock";
  task.rotations = testing::RotationKeysFromRpy({{0.4, 0.1, 0.6},
                                                 {0.3, 1.25, 0.2},
                                                 {0.15, DegToRad(94.0), -0.1},
                                                 {0.15, DegToRad(94.0), -0.2},
                                                 {0.2, 1.1, -0.3},
                                                 {0.2, 0.7, -0.4}});
  const auto demos = testing::PoseTaskDemos(task);
  for (const char* stiffness : {"learned", "scalar"}) {
    LearnAndCheck("task " + task.name, demos, {"quaternion", stiffness});
  }
}

// The data are what they claim: orientations through +-pi and near gimbal lock.
TEST(DmpSuites, PoseTasksCrossPiAndComeNearGimbalLock) {
  double max_pitch_deg = 0.0;
  for (const auto& d : testing::PoseTaskDemos(testing::PoseTasks()[2])) {
    for (const Vec3& rpy : d.rpy_VE_rad) max_pitch_deg = std::max(max_pitch_deg, RadToDeg(rpy.y()));
  }
  EXPECT_GT(max_pitch_deg, 85.0);
  EXPECT_LT(max_pitch_deg, 90.0);
  int wraps = 0;
  for (const auto& d : testing::PoseTaskDemos(testing::PoseTasks()[1])) {
    for (std::size_t k = 1; k < d.size(); ++k) {
      wraps += std::abs(d.rpy_VE_rad[k].z() - d.rpy_VE_rad[k - 1].z()) > kPi;
    }
  }
  EXPECT_GE(wraps, 9);  // every demonstration's yaw wraps through +-pi
  // The screw turns 240 deg: past pi relative to its end.
  const auto screw = testing::PoseTaskDemos(testing::PoseTasks()[3]);
  EXPECT_GT(
      testing::AngleDeg(
          testing::PoseRotation((Vec6() << Vec3::Zero(), screw[0].rpy_VE_rad.front()).finished()),
          testing::PoseRotation((Vec6() << Vec3::Zero(), screw[0].rpy_VE_rad.back()).finished())),
      100.0);  // 240 deg apart reads as 120 deg geodesically
}

// Durations 1-200 s and sizes 2 mm - 3 m, the pick-and-place task scaled in time and space.
// With the defaults in every mode: a movement of 1 s with learned stiffness needs a stiffer
// softest spring than kp_min = 5 1/s^2 (a period of 2.8 s); learning raises it to 20 / T^2
// (core/dmp.hpp, step 4), without which the 1 s cases strayed 0.9-2.4% after T.
TEST(DmpSuites, DurationsFromOneToTwoHundredSecondsAndScalesFromMillimetresToMetres) {
  const auto task = testing::PoseTasks()[4];
  for (double T : {1.0, 3.0, 10.0, 200.0}) {
    for (double size_m : {0.002, 0.1, 3.0}) {
      testing::PoseTaskOptions o;
      o.duration_scale = T / task.duration_s;
      o.size_m = size_m;
      o.rate_hz = std::clamp(500.0 / T, 5.0, 200.0);
      const auto demos = testing::PoseTaskDemos(task, o);
      char name[64];
      std::snprintf(name, sizeof(name), "T %g s size %g m", T, size_m);
      for (const Mode& mode : kModes) {
        LearnAndCheck(name, demos, mode, ParamsFor(mode));
      }
    }
  }
}

}  // namespace
}  // namespace valvesim
