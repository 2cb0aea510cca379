#include "sim/world.hpp"

#include <algorithm>

#include "core/hydrodynamics.hpp"
#include "sim/world_impl.hpp"

namespace valvesim {

World::Impl::Impl(const Scenario& s)
    : scenario(s),
      bullet(s.sim),
      vehicle(s, &bullet),
      panel(s, &bullet),
      servos(s, &bullet, vehicle.body()),
      gripper(s, &bullet, &vehicle, &panel),
      thrusters(s.vehicle, s.seed, s.sim.physics_dt_s),
      perturbations(s),
      contacts(s.contacts.event_impulse_Ns, static_cast<int>(s.panel.valves.size())),
      scratch_commands(s.vehicle.thrusters.size(), 0.0) {
  const auto loads = ArmLinkLoads_B(s.vehicle, s.arm, InitialJoints(s.arm));
  for (std::size_t i = 0; i < 4; ++i) link_wet_weight_N[i] = loads[i].wet_weight_N;
  hull_buoyancy_N = HullBuoyancy_N(s.vehicle, s.arm);
  vehicle_weight_N = s.vehicle.mass_kg * s.vehicle.gravity_m_s2;
  events.reserve(64);
  if (s.vehicle.trim_for_arm) {
    const Vec3 g = vehicle.p_BoG_B();
    events.push_back(
        {0.0, "vehicle_trim", {{"cg_x_B_m", g.x()}, {"cg_y_B_m", g.y()}, {"cg_z_B_m", g.z()}}});
  }
}

World::World(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {}
World::~World() = default;

void World::Step() {
  ApplyPerturbations();
  ApplyHydrodynamics();
  StepPhysics();
}

void World::ApplyPerturbations() {
  Impl& m = *impl_;
  m.perturbations.Update(m.step, m.vehicle.X_WB().linear(), &m.events);
  m.thrusters.SetThrustFactors(m.perturbations.thrust_factors());
}

void World::ApplyHydrodynamics() {
  Impl& m = *impl_;
  const VehicleParams& v = m.scenario.vehicle;
  m.thrusters.Step();
  const Mat3 R_WB = m.vehicle.X_WB().linear();
  Vec6 nu_r;  // velocity of the B origin relative to the water, and angular velocity, in B
  nu_r.head<3>() = R_WB.transpose() * (m.vehicle.v_WBo_W() - m.perturbations.current_W());
  nu_r.tail<3>() = R_WB.transpose() * m.vehicle.w_WB_W();
  m.vehicle.AddWrenchAtBodyOrigin_B(DampingWrench_B(v, nu_r) + m.thrusters.Wrench_B());
  // Hull buoyancy and pushes at the B origin; the vehicle's weight at G; links' wet weights.
  const Vec3 f_at_origin_W =
      BuoyancyForce_W(m.hull_buoyancy_N) + m.perturbations.force_W() + m.external_force_W;
  m.vehicle.AddForceAtBodyPoint_W(f_at_origin_W, Vec3::Zero());
  m.vehicle.AddForceAtBodyPoint_W(Vec3(0.0, 0.0, m.vehicle_weight_N), m.vehicle.p_BoG_B());
  for (int i = 0; i < 4; ++i) {
    m.vehicle.AddLinkForce_W(i, Vec3(0.0, 0.0, m.link_wet_weight_N[static_cast<std::size_t>(i)]));
  }
  m.external_force_W.setZero();
  m.panel.ApplyLoads();
}

void World::StepPhysics() {
  Impl& m = *impl_;
  const double dt = m.scenario.sim.physics_dt_s;
  m.gripper.Step(time_s(), &m.events);
  m.bullet.world.stepSimulation(dt, /*maxSubSteps=*/0, dt);
  ++m.step;
  m.contacts.Scan(&m.bullet.dispatcher, time_s(), &m.events);
}

std::vector<TouchingPair> World::TouchingPairs() {
  Impl& m = *impl_;
  m.bullet.world.performDiscreteCollisionDetection();
  std::vector<TouchingPair> pairs;
  for (int i = 0; i < m.bullet.dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* manifold = m.bullet.dispatcher.getManifoldByIndexInternal(i);
    int a = manifold->getBody0()->getUserIndex();
    int b = manifold->getBody1()->getUserIndex();
    if (a >= kPanelPart) std::swap(a, b);
    if (a < 0 || a >= kNumRobotParts || b < kPanelPart) continue;
    double deepest_m = -1.0;
    for (int j = 0; j < manifold->getNumContacts(); ++j) {
      deepest_m = std::max(deepest_m, -manifold->getContactPoint(j).getDistance());
    }
    if (deepest_m < 0.0) continue;  // within the collision margin, not touching
    // A part of several shapes has a manifold per shape: one entry per pair of parts.
    const std::string part = BodyPartName(a), with = BodyPartName(b);
    const auto same = std::find_if(pairs.begin(), pairs.end(), [&](const TouchingPair& p) {
      return p.part == part && p.with == with;
    });
    if (same == pairs.end()) {
      pairs.push_back({part, with, deepest_m});
    } else {
      same->penetration_m = std::max(same->penetration_m, deepest_m);
    }
  }
  return pairs;
}

void World::SetThrusterCommands(std::span<const double> u) { impl_->thrusters.SetCommands(u); }

AllocationResult World::RequestBodyWrench(const Wrench4& tau_B) {
  Impl& m = *impl_;
  const AllocationResult r = m.thrusters.allocator().AllocateCommands(tau_B, m.scratch_commands);
  m.thrusters.SetCommands(m.scratch_commands);
  return r;
}

void World::SetJointTargets(const ArmJoints& q_rad, const ArmJoints& qd_ff_rad_s) {
  impl_->servos.SetPositionTargets(q_rad, qd_ff_rad_s);
}
void World::SetJointVelocityTargets(const ArmJoints& qd_rad_s) {
  impl_->servos.SetVelocityTargets(qd_rad_s);
}
void World::CloseGripper() { impl_->gripper.Close(time_s(), &impl_->events); }
void World::OpenGripper() { impl_->gripper.Open(time_s(), &impl_->events); }
void World::AddExternalForce_W(const Vec3& f_W) { impl_->external_force_W += f_W; }
void World::AddValveTorque(int k, double torque_Nm) { impl_->panel.AddValveTorque(k, torque_Nm); }

std::int64_t World::step_index() const { return impl_->step; }
double World::time_s() const {
  return static_cast<double>(impl_->step) * impl_->scenario.sim.physics_dt_s;
}

VehicleState World::vehicle() const {
  VehicleState s;
  s.X_WB = impl_->vehicle.X_WB();
  s.v_WB_W = impl_->vehicle.v_WBo_W();
  s.w_WB_W = impl_->vehicle.w_WB_W();
  return s;
}

ArmJoints World::joint_angles() const { return impl_->vehicle.q(); }
ArmJoints World::joint_rates() const { return impl_->vehicle.qd(); }
Pose3 World::X_WE() const { return impl_->gripper.X_WE(); }
int World::num_valves() const { return impl_->panel.num_valves(); }
double World::valve_angle_rad(int k) const { return impl_->panel.angle_rad(k); }
double World::valve_rate_rad_s(int k) const { return impl_->panel.rate_rad_s(k); }
Pose3 World::X_WV(int k) const { return impl_->panel.X_WV(k); }
const GripperStatus& World::gripper() const { return impl_->gripper.status(); }
GraspCheck World::CheckGrasp() const { return impl_->gripper.Check(); }
int World::num_thrusters() const { return impl_->thrusters.size(); }
std::span<const double> World::thruster_commands() const { return impl_->thrusters.commands(); }
std::span<const double> World::thrusts_N() const { return impl_->thrusters.thrusts_N(); }
Vec3 World::current_W() const { return impl_->perturbations.current_W(); }
bool World::camera_occluded() const { return impl_->perturbations.CameraOccludedAt(impl_->step); }
const ContactStats& World::contact_stats() const { return impl_->contacts.stats(); }

int World::solver_iterations_last_step() const {
  const BulletWorld& b = impl_->bullet;
  return b.gauss_seidel != nullptr ? b.gauss_seidel->iterations_last_step() : 0;
}

int World::solver_fallbacks() const {
  const BulletWorld& b = impl_->bullet;
  return b.direct != nullptr ? b.direct->fallbacks() : b.gauss_seidel->fallbacks();
}

SceneState World::scene_state() const {
  SceneState scene;
  scene.X_WB = impl_->vehicle.X_WB();
  scene.q_arm = impl_->vehicle.q();
  scene.jaw_gap_m = impl_->gripper.status().gap_m;
  scene.valve_angle_rad.resize(static_cast<std::size_t>(num_valves()));
  for (int k = 0; k < num_valves(); ++k)
    scene.valve_angle_rad[static_cast<std::size_t>(k)] = valve_angle_rad(k);
  return scene;
}

void World::DrainEvents(std::vector<Event>* out) {
  for (Event& e : impl_->events) out->push_back(std::move(e));
  impl_->events.clear();
}

double World::weight_N() const {
  const Scenario& s = impl_->scenario;
  double w = impl_->vehicle_weight_N;
  for (const JointParams* j : s.arm.joints()) w += j->link_mass_kg * s.vehicle.gravity_m_s2;
  return w;
}

double World::buoyancy_N() const {
  double b = impl_->hull_buoyancy_N;
  for (const JointParams* j : impl_->scenario.arm.joints()) b += j->link_buoyancy_N;
  return b;
}

Vec3 World::centre_of_gravity_B() const { return impl_->vehicle.p_BoG_B(); }
double World::inertial_mass_kg() const { return impl_->vehicle.total_mass_kg(); }
Vec3 World::system_com_W() const { return impl_->vehicle.system_com_W(); }
Vec3 World::system_momentum_W() const { return impl_->vehicle.system_momentum_W(); }

}  // namespace valvesim
