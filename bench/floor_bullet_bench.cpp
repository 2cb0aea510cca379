// The physics floor: what Bullet alone costs per 1 ms step for a body like valvesim's, so the
// loop's physics can be judged against it on any machine (scripts/bench.sh prints the ratio).
// A double-precision btMultiBody floating base with the Girona500's mass and inertia (rigid +
// added, as valvesim integrates it) and the 4-link arm of the same masses, inertias and link
// lengths, one collision capsule per body, the arm driven by its 4 joint motors (position
// servos with the scenario's gains and torque limits) along a slow sine about its initial
// pose, so that the solver has coupled rows to iterate on as in the loop (an arm at rest with
// no load converges in one iteration), and a static panel box where the scenario puts it, out
// of reach. The same world type, solver iterations and residual threshold as the loop;
// no hydrodynamics, no joint limits, no valves, no contacts. Plain Bullet: nothing of sim/.
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/arm_kinematics.hpp"
#include "core/hydrodynamics.hpp"
#include "core/scenario.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "the floor uses Bullet's double precision");

namespace valvesim {
namespace {

btVector3 Bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }

// The residual threshold of sim/bullet_world.hpp (kSolverResidualThreshold).
constexpr double kResidualThreshold = 1e-12;

class Floor {
 public:
  explicit Floor(const Scenario& s) : dt_s_(s.sim.physics_dt_s) {
    world_.setGravity(btVector3(0, 0, 0));
    world_.getSolverInfo().m_numIterations = s.sim.solver_iterations;
    world_.getSolverInfo().m_leastSquaresResidualThreshold = kResidualThreshold;
    BuildVehicle(s);
    BuildPanel(s);
  }
  ~Floor() {
    for (auto& m : motors_) world_.removeMultiBodyConstraint(m.get());
    for (auto& c : colliders_) world_.removeCollisionObject(c.get());
    world_.removeCollisionObject(&panel_);
    world_.removeMultiBody(mb_.get());
  }
  void Step() {
    // Each joint +-0.2 rad about its initial angle, periods 6-9 s (0.21 rad/s at most).
    const double t_s = static_cast<double>(step_++) * dt_s_;
    for (int i = 0; i < 4; ++i) {
      const double w_rad_s = 2.0 * kPi / (6.0 + i);
      const auto k = static_cast<std::size_t>(i);
      motors_[k]->setPositionTarget(q0_[i] + 0.2 * std::sin(w_rad_s * t_s), gain_dt_[k]);
      motors_[k]->setVelocityTarget(0.2 * w_rad_s * std::cos(w_rad_s * t_s), 1.0);
    }
    world_.stepSimulation(dt_s_, /*maxSubSteps=*/0, dt_s_);
  }

 private:
  void BuildVehicle(const Scenario& s) {
    const BaseMassProperties mp =
        VehicleBaseMassProperties(s.vehicle, EffectiveCentreOfGravity_B(s.vehicle, s.arm));
    mb_ = std::make_unique<btMultiBody>(4, mp.mass_kg, Bt(mp.I_C_B_kgm2.diagonal()),
                                        /*fixedBase=*/false, /*canSleep=*/false);
    mb_->setBaseWorldTransform(
        btTransform(btMatrix3x3::getIdentity(), Bt(s.vehicle.initial_position_W_m)));
    const ArmParams& arm = s.arm;
    const auto joints = arm.joints();
    const Vec3 axes[4] = {Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitY(), Vec3::UnitZ()};
    const Vec3 offsets[4] = {arm.mount_position_B_m - mp.p_BoC_B_m, arm.elevation_offset_m,
                             arm.elbow_offset_m, arm.roll_offset_m};
    for (int i = 0; i < 4; ++i) {
      const JointParams& j = *joints[static_cast<std::size_t>(i)];
      const Vec3 pivot = i == 0 ? offsets[0] : Vec3(offsets[i] - joints[i - 1]->link_com_m);
      mb_->setupRevolute(i, j.link_mass_kg, Bt(j.link_inertia_kgm2), i - 1,
                         btQuaternion::getIdentity(), Bt(axes[i]), Bt(pivot), Bt(j.link_com_m),
                         /*disableParentCollision=*/true);
    }
    mb_->finalizeMultiDof();
    mb_->setLinearDamping(0.0);
    mb_->setAngularDamping(0.0);
    mb_->setHasSelfCollision(false);
    mb_->setUseGyroTerm(true);
    q0_ = InitialJoints(arm);
    for (int i = 0; i < 4; ++i) mb_->setJointPos(i, q0_[i]);
    world_.addMultiBody(mb_.get());
    AddCollider(
        -1, std::make_unique<btCapsuleShapeX>(
                s.vehicle.hull_radius_m, s.vehicle.hull_length_m - 2.0 * s.vehicle.hull_radius_m));
    for (int i = 0; i < 4; ++i) {
      const JointParams& j = *joints[static_cast<std::size_t>(i)];
      AddCollider(i, std::make_unique<btCapsuleShapeX>(j.link_radius_m, 0.1));
      auto motor =
          std::make_unique<btMultiBodyJointMotor>(mb_.get(), i, 0.0, j.max_torque_Nm * dt_s_);
      motor->setErp(1.0);
      motor->setRhsClamp(j.max_speed_rad_s);
      gain_dt_[static_cast<std::size_t>(i)] = j.position_gain_1_s * dt_s_;
      motor->setPositionTarget(q0_[i], gain_dt_[static_cast<std::size_t>(i)]);
      motor->setVelocityTarget(0.0, 1.0);
      world_.addMultiBodyConstraint(motor.get());
      motors_.push_back(std::move(motor));
    }
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_v;
    mb_->forwardKinematics(scratch_q, scratch_v);
    mb_->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);
  }

  void AddCollider(int link, std::unique_ptr<btCollisionShape> shape) {
    auto col = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), link);
    col->setCollisionShape(shape.get());
    col->setActivationState(DISABLE_DEACTIVATION);
    world_.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter,
                              btBroadphaseProxy::AllFilter);
    if (link < 0) {
      mb_->setBaseCollider(col.get());
    } else {
      mb_->getLink(link).m_collider = col.get();
    }
    shapes_.push_back(std::move(shape));
    colliders_.push_back(std::move(col));
  }

  void BuildPanel(const Scenario& s) {
    const PanelParams& p = s.panel;
    panel_shape_ =
        std::make_unique<btBoxShape>(btVector3(p.width_m / 2, p.height_m / 2, p.depth_m / 2));
    const Pose3 X_WP = p.X_WP();
    const Vec3 centre_W = X_WP * Vec3(0, 0, p.depth_m / 2);
    btMatrix3x3 R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) R[r][c] = X_WP.linear()(r, c);
    }
    panel_.setWorldTransform(btTransform(R, Bt(centre_W)));
    panel_.setCollisionShape(panel_shape_.get());
    world_.addCollisionObject(&panel_, btBroadphaseProxy::StaticFilter,
                              btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  }

  double dt_s_;
  std::int64_t step_ = 0;
  ArmJoints q0_ = ArmJoints::Zero();
  std::array<double, 4> gain_dt_{};
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_{&config_};
  btDbvtBroadphase broadphase_;
  btMultiBodyConstraintSolver solver_;
  btMultiBodyDynamicsWorld world_{&dispatcher_, &broadphase_, &solver_, &config_};
  std::unique_ptr<btMultiBody> mb_;
  std::vector<std::unique_ptr<btCollisionShape>> shapes_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors_;
  std::unique_ptr<btBoxShape> panel_shape_;
  btCollisionObject panel_;
};

// Per step, at the scenario's default solver iterations (and at 10, the physics bench's other
// setting). Wall time, like the loop's own timing.json.
void BM_BulletFloorStep(benchmark::State& state) {
  Scenario s;
  s.sim.solver_iterations = static_cast<int>(state.range(0));
  Floor floor(s);
  for (int i = 0; i < 1000; ++i) floor.Step();
  for (auto _ : state) floor.Step();
}
BENCHMARK(BM_BulletFloorStep)
    ->Arg(Scenario().sim.solver_iterations)
    ->Arg(10)
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

}  // namespace
}  // namespace valvesim

BENCHMARK_MAIN();
