#include "sim/world.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "core/hydrodynamics.hpp"
#include "sim/bullet_conversions.hpp"

namespace valvesim {

struct World::Impl {
  const Scenario& scenario;
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};
  std::unique_ptr<btMultiBody> vehicle;
  Vec3 external_force_W = Vec3::Zero();
  Vec3 current_W = Vec3::Zero();
  Vec3 p_GB_B = Vec3::Zero();  // B origin seen from the centre of gravity G (Bullet's base frame)

  explicit Impl(const Scenario& s) : scenario(s) {
    world.setGravity(btVector3(0, 0, 0));
    const VehicleParams& v = s.vehicle;
    const double mass = v.mass_kg + v.added_mass_kg.x();
    const Vec3 inertia = v.inertia_kgm2 + v.added_inertia_kgm2;
    vehicle = std::make_unique<btMultiBody>(0, mass, ToBt(inertia), /*fixedBase=*/false,
                                            /*canSleep=*/false);
    vehicle->setLinearDamping(0.0);  // all damping is hydrodynamic, applied explicitly
    vehicle->setAngularDamping(0.0);
    p_GB_B = -v.p_BoG_B_m;
    const Mat3 R_WB = RotationFromRpy(DegToRad(v.initial_rpy_deg.x()),
                                      DegToRad(v.initial_rpy_deg.y()),
                                      DegToRad(v.initial_rpy_deg.z()));
    const Vec3 p_WG = v.initial_position_W_m + R_WB * v.p_BoG_B_m;
    vehicle->setBaseWorldTransform(ToBt(MakePose(R_WB, p_WG)));
    vehicle->finalizeMultiDof();
    world.addMultiBody(vehicle.get());
  }

  ~Impl() { world.removeMultiBody(vehicle.get()); }

  Mat3 R_WB() const { return FromBt(vehicle->getWorldToBaseRot().inverse()).matrix(); }
  Vec3 p_WG() const { return FromBt(vehicle->getBasePos()); }
  double weight_N() const { return scenario.vehicle.mass_kg * scenario.vehicle.gravity_m_s2; }
  double buoyancy_N() const { return weight_N() + scenario.vehicle.net_buoyancy_N; }

  void ApplyForces() {
    const VehicleParams& v = scenario.vehicle;
    const Mat3 R = R_WB();
    const Vec3 r_GB_W = R * p_GB_B;  // lever arm from G to the B origin
    const Vec3 w_W = FromBt(vehicle->getBaseOmega());
    const Vec3 v_B_W = FromBt(vehicle->getBaseVel()) + w_W.cross(r_GB_W);
    Vec6 nu_r;
    nu_r.head<3>() = R.transpose() * (v_B_W - current_W);
    nu_r.tail<3>() = R.transpose() * w_W;
    const Vec6 tau_B = DampingWrench_B(v, nu_r);

    // Forces acting at the B origin: damping, buoyancy, external pushes. Weight acts at G.
    const Vec3 f_at_B_W = R * tau_B.head<3>() + BuoyancyForce_W(buoyancy_N()) + external_force_W;
    const Vec3 f_weight_W(0.0, 0.0, weight_N());
    const Vec3 torque_G_W = R * tau_B.tail<3>() + r_GB_W.cross(f_at_B_W);
    vehicle->addBaseForce(ToBt(Vec3(f_at_B_W + f_weight_W)));
    vehicle->addBaseTorque(ToBt(torque_G_W));
    external_force_W.setZero();
  }
};

World::World(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
World::~World() = default;

void World::AddExternalForce_W(const Vec3& f_W) { impl_->external_force_W += f_W; }
void World::SetCurrent_W(const Vec3& v_current_W) { impl_->current_W = v_current_W; }

void World::ApplyHydrodynamics() { impl_->ApplyForces(); }

void World::StepPhysics() {
  const double dt = impl_->scenario.sim.physics_dt_s;
  impl_->world.stepSimulation(dt, /*maxSubSteps=*/0, dt);
  time_s_ += dt;
}

VehicleState World::vehicle() const {
  VehicleState s;
  const Mat3 R = impl_->R_WB();
  const Vec3 r_GB_W = R * impl_->p_GB_B;
  s.X_WB = MakePose(R, impl_->p_WG() + r_GB_W);
  s.w_WB_W = FromBt(impl_->vehicle->getBaseOmega());
  s.v_WB_W = FromBt(impl_->vehicle->getBaseVel()) + s.w_WB_W.cross(r_GB_W);
  return s;
}

double World::weight_N() const { return impl_->weight_N(); }
double World::buoyancy_N() const { return impl_->buoyancy_N(); }

}  // namespace valvesim
