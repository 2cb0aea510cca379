#include "sim/panel_multibody.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>

#include "sim/bullet_conversions.hpp"

namespace valvesim {
namespace {

constexpr double kShapeMargin_m = 0.001;
constexpr double kValveMass_kg = 0.5;  // irrelevant to the motion: the CoM is on the hinge axis
constexpr double kStopMaxTorque_Nm = 1000.0;

}  // namespace

bool ValveFriction::Idle() const {
  if (held || m_bodyA->getJointVel(m_linkA) != 0.0) return false;
  for (int i = 0; i < dispatcher_->getNumManifolds(); ++i) {
    const btPersistentManifold* m = dispatcher_->getManifoldByIndexInternal(i);
    if ((m->getBody0() == valve_ || m->getBody1() == valve_) && m->getNumContacts() > 0) {
      return false;
    }
  }
  return true;
}

void ValveFriction::createConstraintRows(btMultiBodyConstraintArray& rows,
                                         btMultiBodyJacobianData& data,
                                         const btContactSolverInfo& info) {
  if (!Idle()) btMultiBodyJointMotor::createConstraintRows(rows, data, info);
}

PanelMultibody::PanelMultibody(const Scenario& s, BulletWorld* bw)
    : bw_(bw), valves_(s.panel.valves), pending_torque_(s.panel.valves.size(), 0.0) {
  const PanelParams& p = s.panel;
  const int n = num_valves();
  const double dt = s.sim.physics_dt_s;
  mb_ = std::make_unique<btMultiBody>(n, 0.0, btVector3(0, 0, 0), /*fixedBase=*/true,
                                      /*canSleep=*/false);
  const Vec3 p_PPbase_P(0, 0, p.depth_m / 2);
  mb_->setBaseWorldTransform(ToBt(Pose3(p.X_WP() * MakePose(Mat3::Identity(), p_PPbase_P))));
  for (int k = 0; k < n; ++k) {
    const ValveParams& v = valves_[static_cast<std::size_t>(k)];
    const Vec3 p_PV_P = p.X_PV(k, 0.0).translation();
    const double I = v.inertia_kgm2;
    mb_->setupRevolute(k, kValveMass_kg, btVector3(I, I, I), -1, btQuaternion::getIdentity(),
                       btVector3(0, 0, 1), ToBt(Vec3(p_PV_P - p_PPbase_P)), btVector3(0, 0, 0),
                       /*disableParentCollision=*/true);
  }
  mb_->finalizeMultiDof();
  mb_->setLinearDamping(0.0);
  mb_->setAngularDamping(0.0);
  mb_->setHasSelfCollision(false);
  for (int k = 0; k < n; ++k)
    mb_->setJointPos(k, DegToRad(valves_[static_cast<std::size_t>(k)].initial_angle_deg));
  bw_->world.addMultiBody(mb_.get());
  BuildColliders(s);
  for (int k = 0; k < n; ++k) {
    const ValveParams& v = valves_[static_cast<std::size_t>(k)];
    auto motor = std::make_unique<ValveFriction>(
        mb_.get(), k, v.breakaway_torque_Nm * dt,
        valve_colliders_[static_cast<std::size_t>(k)].get(), &bw_->dispatcher);
    motor->setVelocityTarget(0.0, 1.0);
    motor->setPositionTarget(0.0, 0.0);
    bw_->world.addMultiBodyConstraint(motor.get());
    friction_.push_back(std::move(motor));
    if (v.has_end_stops) {
      auto stop = std::make_unique<btMultiBodyJointLimitConstraint>(
          mb_.get(), k, DegToRad(v.min_angle_deg), DegToRad(v.max_angle_deg));
      stop->setMaxAppliedImpulse(kStopMaxTorque_Nm * dt);
      bw_->world.addMultiBodyConstraint(stop.get());
      stops_.push_back(std::move(stop));
    }
  }
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  mb_->forwardKinematics(scratch_q, scratch_v);
  mb_->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);
}

PanelMultibody::~PanelMultibody() {
  for (auto& c : stops_) bw_->world.removeMultiBodyConstraint(c.get());
  for (auto& c : friction_) bw_->world.removeMultiBodyConstraint(c.get());
  for (auto& c : valve_colliders_) bw_->world.removeCollisionObject(c.get());
  bw_->world.removeCollisionObject(panel_collider_.get());
  bw_->world.removeMultiBody(mb_.get());
}

btCollisionShape* PanelMultibody::Keep(std::unique_ptr<btCollisionShape> shape) {
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

void PanelMultibody::BuildColliders(const Scenario& s) {
  const PanelParams& p = s.panel;
  auto* box =
      Keep(std::make_unique<btBoxShape>(btVector3(p.width_m / 2, p.height_m / 2, p.depth_m / 2)));
  box->setMargin(kShapeMargin_m);
  panel_collider_ = std::make_unique<PartCollider>(mb_.get(), -1, kPanelPart);
  panel_collider_->setCollisionShape(box);
  panel_collider_->setFriction(s.contacts.friction);
  panel_collider_->setRestitution(s.contacts.restitution);
  bw_->world.addCollisionObject(panel_collider_.get(), btBroadphaseProxy::StaticFilter,
                                btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
  mb_->setBaseCollider(panel_collider_.get());

  // Valve handle: the cross-bar along x_V at V, the stem along z_V from V to the face.
  const double rb = p.crossbar_diameter_m / 2;
  const double rs = p.stem_diameter_m / 2;
  auto* bar = Keep(std::make_unique<btCylinderShapeX>(btVector3(p.crossbar_length_m / 2, rb, rb)));
  auto* stem = Keep(std::make_unique<btCylinderShapeZ>(btVector3(rs, rs, p.stem_length_m / 2)));
  bar->setMargin(kShapeMargin_m);
  stem->setMargin(kShapeMargin_m);
  auto* handle = static_cast<btCompoundShape*>(Keep(std::make_unique<btCompoundShape>()));
  handle->addChildShape(btTransform::getIdentity(), bar);
  handle->addChildShape(
      btTransform(btMatrix3x3::getIdentity(), btVector3(0, 0, p.stem_length_m / 2)), stem);
  for (int k = 0; k < num_valves(); ++k) {
    auto col = std::make_unique<PartCollider>(mb_.get(), k, kPanelPart + 1 + k);
    col->setCollisionShape(handle);
    col->setFriction(s.contacts.friction);
    col->setRestitution(s.contacts.restitution);
    bw_->world.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter,
                                  btBroadphaseProxy::AllFilter);
    mb_->getLink(k).m_collider = col.get();
    valve_colliders_.push_back(std::move(col));
  }
}

Pose3 PanelMultibody::X_WV(int k) const {
  const Mat3 R = FromBt(mb_->localFrameToWorld(k, btMatrix3x3::getIdentity()));
  return MakePose(R, FromBt(mb_->localPosToWorld(k, btVector3(0, 0, 0))));
}

void PanelMultibody::ApplyLoads() {
  for (int k = 0; k < num_valves(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double viscous = -valves_[i].viscous_Nm_s_rad * mb_->getJointVel(k);
    mb_->addJointTorque(k, viscous + pending_torque_[i]);
    pending_torque_[i] = 0.0;
  }
}

}  // namespace valvesim
