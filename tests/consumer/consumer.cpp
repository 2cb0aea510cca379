// A valvesim user's program: it learns the DMP from the installed demonstrations and runs one
// episode of the installed nominal scenario through the library API, with an end-effector
// controller of its own (valvesim::EndEffectorController) in place of the hierarchical one.
//
// Its controller: the arm reaches the desired E by inverse kinematics when it can (the jaws
// turned to the desired orientation by the roll joint), and the vehicle creeps so that the
// target comes to a point comfortably inside the arm's reach; no approach alignment, no
// keep-out. Prints one line "steps=N resets=N outcome=... success=0|1 excursion_m=..." and
// exits 0 when the episode ran with this controller.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <valvesim/core/arm_ik.hpp>
#include <valvesim/core/dmp.hpp>
#include <valvesim/core/end_effector_controller.hpp>
#include <valvesim/scenarios/demonstration_io.hpp>
#include <valvesim/scenarios/scenario_io.hpp>
#include <valvesim/sim/simulation.hpp>
#include <vector>

namespace {

using namespace valvesim;

class ArmFirstController final : public EndEffectorController {
 public:
  explicit ArmFirstController(const ArmParams& arm)
      : arm_(arm),
        ik_(arm),
        X_AB_(X_BA(arm).inverse()),
        p_BE_home_(X_BE(arm, ArmJoints(0.0, kNominalGraspElevation_rad,
                                       kPi / 2.0 - kNominalGraspElevation_rad, 0.0))
                       .translation()) {}

  void Reset(const Pose3&) override { ++resets_; }

  ControllerOutput Step(const DesiredEePose& target, const ArmJoints& q, const Pose3&) override {
    ++steps_;
    ControllerOutput out;
    const Vec3 p_BE = target.X_BE.translation();
    const IkSolutions ik = ik_.Solve(X_AB_ * p_BE, 0.02, q[0]);
    out.ik_verdict = ik.verdict;
    if (ik.count > 0) {
      out.q_target = ik.q[ArmIk::ClosestIndex(ik, q)];
      out.level = ControlLevel::kArm;
    } else {
      out.q_target = ik_.ClosestFeasible(X_AB_ * p_BE, 0.02);
      out.level = ControlLevel::kVehicleReach;
      out.ik_fallback = previous_ == ControlLevel::kArm;
      ik_fallbacks_ += out.ik_fallback ? 1 : 0;
    }
    // The jaws: the roll that turns x_E (at roll 0) onto the desired x axis, about z_E.
    out.q_target[3] = 0.0;
    const Mat3 R_BE0 = X_BE(arm_, out.q_target).linear();
    const Vec3 x_des_B = target.X_BE.linear().col(0);
    out.q_target[3] = std::atan2(x_des_B.dot(R_BE0.col(1)), x_des_B.dot(R_BE0.col(0)));
    // The vehicle brings the target to the arm's home point, at most 0.15 m/s.
    Vec3 v_B = 0.5 * (p_BE - p_BE_home_);
    if (v_B.norm() > 0.15) v_B *= 0.15 / v_B.norm();
    out.nu_B = BodyVelocity(v_B.x(), v_B.y(), v_B.z(), 0.0);
    out.station_keeping = false;
    out.previous_level = previous_;
    out.switched = out.level != previous_;
    previous_ = out.level;
    out.face_clearance_m = INFINITY;
    return out;
  }

  std::int64_t ik_fallbacks() const override { return ik_fallbacks_; }
  long steps() const { return steps_; }
  long resets() const { return resets_; }

 private:
  ArmParams arm_;
  ArmIk ik_;
  Pose3 X_AB_;
  Vec3 p_BE_home_;
  ControlLevel previous_ = ControlLevel::kArm;
  std::int64_t ik_fallbacks_ = 0;
  long steps_ = 0;
  long resets_ = 0;
};

}  // namespace

int main() {
  const std::filesystem::path data_dir = VALVESIM_DATA_DIR;
  try {
    LoadOptions options;
    options.data_dir = data_dir;
    options.overrides = {"camera/mode=model"};  // the detection model: no rendering needed
    const Scenario scenario = LoadScenarioFile(data_dir / "scenarios" / "nominal.json", options);
    std::vector<Demonstration> demos;
    for (const std::string& file : scenario.demonstrations.files) {
      demos.push_back(ReadDemonstrationCsv(file));
    }
    const DmpModel model = LearnDmp(demos, scenario.dmp);

    ArmFirstController controller(scenario.arm);
    Simulation sim(
        scenario,
        {.mode = EpisodeSpec::Mode::kReproduce, .model = &model, .controller = &controller}, {});
    const RunSummary& summary = sim.Run();
    std::printf("steps=%ld resets=%ld outcome=%s success=%d excursion_m=%.3f ik_fallbacks=%lld\n",
                controller.steps(), controller.resets(), summary.outcome.c_str(),
                summary.success ? 1 : 0, summary.vehicle_excursion_m.value_or(0.0),
                static_cast<long long>(summary.ik_fallbacks.value_or(-1)));
    return controller.steps() > 0 && summary.outcome != "not_run" ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 2;
  }
}
