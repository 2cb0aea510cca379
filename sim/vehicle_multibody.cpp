#include "sim/vehicle_multibody.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "sim/bullet_conversions.hpp"

namespace valvesim {
namespace {

constexpr double kShapeMargin_m = 0.002;  // collision margin of boxes (Bullet's 0.04 is too big)
constexpr double kPalmThickness_m = 0.01;

// Principal axes of a symmetric inertia: R_BBt (columns = axes in B, each matched to the B axis
// it is closest to) and the moments. Identity when the tensor is already diagonal.
void PrincipalAxes(const Mat3& I, Mat3* R_BBt, Vec3* moments) {
  const double off = std::abs(I(0, 1)) + std::abs(I(0, 2)) + std::abs(I(1, 2));
  if (off <= 1e-12 * I.trace()) {
    *R_BBt = Mat3::Identity();
    *moments = I.diagonal();
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(I);
  bool used[3] = {false, false, false};
  for (int j = 0; j < 3; ++j) {
    int best = -1;
    for (int k = 0; k < 3; ++k) {
      if (!used[k] &&
          (best < 0 || std::abs(es.eigenvectors()(j, k)) > std::abs(es.eigenvectors()(j, best)))) {
        best = k;
      }
    }
    used[best] = true;
    const double sign = es.eigenvectors()(j, best) < 0.0 ? -1.0 : 1.0;
    R_BBt->col(j) = sign * es.eigenvectors().col(best);
    (*moments)[j] = es.eigenvalues()[best];
  }
  if (R_BBt->determinant() < 0.0) R_BBt->col(2) *= -1.0;
}

// Transform of a capsule along x centred between a and b, in a frame where a and b are given.
btTransform SegmentTransform(const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const Eigen::Quaterniond q = d.norm() > 1e-9
                                   ? Eigen::Quaterniond::FromTwoVectors(Vec3::UnitX(), d)
                                   : Eigen::Quaterniond::Identity();
  return ToBt(MakePose(q.toRotationMatrix(), 0.5 * (a + b)));
}

btTransform Translation(const Vec3& p) { return ToBt(MakePose(Mat3::Identity(), p)); }

}  // namespace

VehicleMultibody::VehicleMultibody(const Scenario& s, BulletWorld* bw)
    : bw_(bw), gripper_(s.arm.gripper) {
  BuildBase(s);
  BuildLinks(s.arm);
  mb_->finalizeMultiDof();
  mb_->setLinearDamping(0.0);  // every damping is hydrodynamic, applied explicitly
  mb_->setAngularDamping(0.0);
  mb_->setHasSelfCollision(false);
  mb_->setUseGyroTerm(true);
  const ArmJoints q0 = InitialJoints(s.arm);
  for (int i = 0; i < 4; ++i) mb_->setJointPos(i, q0[i]);
  bw_->world.addMultiBody(mb_.get());
  BuildColliders(s);
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  mb_->forwardKinematics(scratch_q, scratch_v);
  mb_->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);
}

VehicleMultibody::~VehicleMultibody() {
  for (auto& c : colliders_) {
    if (c) bw_->world.removeCollisionObject(c.get());
  }
  bw_->world.removeMultiBody(mb_.get());
}

void VehicleMultibody::BuildBase(const Scenario& s) {
  const VehicleParams& v = s.vehicle;
  p_BoG_B_ = EffectiveCentreOfGravity_B(v, s.arm);
  const BaseMassProperties mp = VehicleBaseMassProperties(v, p_BoG_B_);
  Mat3 R_BBt;
  Vec3 moments;
  PrincipalAxes(mp.I_C_B_kgm2, &R_BBt, &moments);
  X_BBt_ = MakePose(R_BBt, mp.p_BoC_B_m);
  X_BtB_ = X_BBt_.inverse();
  mb_ = std::make_unique<btMultiBody>(4, mp.mass_kg, ToBt(moments), /*fixedBase=*/false,
                                      /*canSleep=*/false);
  const Vec3 rpy = v.initial_rpy_deg * (kPi / 180.0);
  const Pose3 X_WB0 = MakePose(RotationFromRpy(rpy), v.initial_position_W_m);
  mb_->setBaseWorldTransform(ToBt(Pose3(X_WB0 * X_BBt_)));
}

void VehicleMultibody::BuildLinks(const ArmParams& arm) {
  const auto joints = arm.joints();
  const Vec3 axes[4] = {Vec3::UnitZ(), Vec3::UnitY(), Vec3::UnitY(), Vec3::UnitZ()};
  const Vec3 offsets[4] = {Vec3::Zero(), arm.elevation_offset_m, arm.elbow_offset_m,
                           arm.roll_offset_m};
  tool_offset_L3_ = arm.tool_offset_m;
  for (int i = 0; i < 4; ++i) {
    const JointParams& j = *joints[static_cast<std::size_t>(i)];
    link_com_L_[static_cast<std::size_t>(i)] = j.link_com_m;
    link_mass_[static_cast<std::size_t>(i)] = j.link_mass_kg;
    Vec3 parent_com_to_pivot;
    Eigen::Quaterniond rot_parent_to_this = Eigen::Quaterniond::Identity();
    if (i == 0) {
      // Parent is the base frame Bt; L0 is parallel to A = B at zero angle: R_L0Bt = R_BBt.
      parent_com_to_pivot = X_BtB_ * arm.mount_position_B_m;
      rot_parent_to_this = Eigen::Quaterniond(X_BBt_.linear());
    } else {
      parent_com_to_pivot = offsets[i] - link_com_L_[static_cast<std::size_t>(i - 1)];
    }
    mb_->setupRevolute(i, j.link_mass_kg, ToBt(j.link_inertia_kgm2), i - 1,
                       ToBt(rot_parent_to_this), ToBt(axes[i]), ToBt(parent_com_to_pivot),
                       ToBt(j.link_com_m), /*disableParentCollision=*/true);
  }
}

btCollisionShape* VehicleMultibody::Keep(std::unique_ptr<btCollisionShape> shape) {
  shapes_.push_back(std::move(shape));
  return shapes_.back().get();
}

void VehicleMultibody::AddCollider(int part, int link, btCollisionShape* shape,
                                   const ContactParams& c) {
  auto col = std::make_unique<PartCollider>(mb_.get(), link, part);
  col->setCollisionShape(shape);
  col->setFriction(c.friction);
  col->setRestitution(c.restitution);
  bw_->world.addCollisionObject(col.get(), btBroadphaseProxy::DefaultFilter,
                                btBroadphaseProxy::AllFilter);
  if (link < 0) {
    mb_->setBaseCollider(col.get());
  } else {
    mb_->getLink(link).m_collider = col.get();
  }
  colliders_[static_cast<std::size_t>(part)] = std::move(col);
}

void VehicleMultibody::BuildColliders(const Scenario& s) {
  // Hull: three capsules along x_B, placed in the base frame Bt.
  const VehicleParams& v = s.vehicle;
  auto* hull = static_cast<btCompoundShape*>(Keep(std::make_unique<btCompoundShape>()));
  const double cyl = std::max(0.0, v.hull_length_m - 2.0 * v.hull_radius_m);
  auto* capsule = Keep(std::make_unique<btCapsuleShapeX>(v.hull_radius_m, cyl));
  for (const Vec3& c : HullCapsuleCentres_B(v)) {
    hull->addChildShape(ToBt(Pose3(X_BtB_ * MakePose(Mat3::Identity(), c))), capsule);  // B axes
  }
  AddCollider(kVehiclePart, -1, hull, s.contacts);

  // Arm links 0..2: a capsule along the segment to the next joint, in the CoM frame K_i.
  const ArmParams& arm = s.arm;
  const auto joints = arm.joints();
  const Vec3 ends[3] = {arm.elevation_offset_m, arm.elbow_offset_m, arm.roll_offset_m};
  for (int i = 0; i < 3; ++i) {
    const double r = joints[static_cast<std::size_t>(i)]->link_radius_m;
    const Vec3& c = link_com_L_[static_cast<std::size_t>(i)];
    auto* compound = static_cast<btCompoundShape*>(Keep(std::make_unique<btCompoundShape>()));
    btCollisionShape* seg = Keep(std::make_unique<btCapsuleShapeX>(r, ends[i].norm()));
    compound->addChildShape(SegmentTransform(-c, ends[i] - c), seg);
    AddCollider(kArmSlewPart + i, i, compound, s.contacts);
  }
  BuildWristCollider(s);
}

void VehicleMultibody::BuildWristCollider(const Scenario& s) {
  // Palm + two jaws (children 0, 1, 2); SetJawGap places the jaws.
  const GripperParams& g = s.arm.gripper;
  wrist_shape_ = static_cast<btCompoundShape*>(Keep(std::make_unique<btCompoundShape>()));
  auto* palm = Keep(std::make_unique<btBoxShape>(
      btVector3(g.jaw_width_m / 2, g.open_width_m / 2 + g.jaw_thickness_m, kPalmThickness_m / 2)));
  auto* jaw = Keep(std::make_unique<btBoxShape>(
      btVector3(g.jaw_width_m / 2, g.jaw_thickness_m / 2, g.jaw_length_m / 2)));
  palm->setMargin(kShapeMargin_m);
  jaw->setMargin(kShapeMargin_m);
  const Vec3& c3 = link_com_L_[3];
  const Vec3 palm_L3 =
      tool_offset_L3_ + Vec3(0, 0, g.jaw_tip_beyond_tcp_m - g.jaw_length_m - kPalmThickness_m / 2);
  wrist_shape_->addChildShape(Translation(palm_L3 - c3), palm);
  wrist_shape_->addChildShape(Translation(Vec3::Zero()), jaw);
  wrist_shape_->addChildShape(Translation(Vec3::Zero()), jaw);
  AddCollider(kArmWristPart, 3, wrist_shape_, s.contacts);
  SetJawGap(g.open_width_m);
}

void VehicleMultibody::SetJawGap(double gap_m) {
  const GripperParams& g = gripper_;
  const Vec3& c3 = link_com_L_[3];
  const double y = gap_m / 2 + g.jaw_thickness_m / 2;
  const double z = g.jaw_tip_beyond_tcp_m - g.jaw_length_m / 2;
  wrist_shape_->updateChildTransform(1, Translation(tool_offset_L3_ + Vec3(0, y, z) - c3), false);
  wrist_shape_->updateChildTransform(2, Translation(tool_offset_L3_ + Vec3(0, -y, z) - c3), true);
}

Pose3 VehicleMultibody::X_WB() const {
  const Mat3 R_WBt = FromBt(mb_->getWorldToBaseRot().inverse()).toRotationMatrix();
  return MakePose(R_WBt, FromBt(mb_->getBasePos())) * X_BtB_;
}

Vec3 VehicleMultibody::w_WB_W() const { return FromBt(mb_->getBaseOmega()); }

Vec3 VehicleMultibody::v_WBo_W() const {
  const Vec3 p_WC = FromBt(mb_->getBasePos());
  return FromBt(mb_->getBaseVel()) + w_WB_W().cross(X_WB().translation() - p_WC);
}

ArmJoints VehicleMultibody::q() const {
  ArmJoints q;
  for (int i = 0; i < 4; ++i) q[i] = mb_->getJointPos(i);
  return q;
}

ArmJoints VehicleMultibody::qd() const {
  ArmJoints qd;
  for (int i = 0; i < 4; ++i) qd[i] = mb_->getJointVel(i);
  return qd;
}

Pose3 VehicleMultibody::X_WL(int i) const {
  const Mat3 R_WK = FromBt(mb_->localFrameToWorld(i, btMatrix3x3::getIdentity()));
  const Vec3 p_WK = FromBt(mb_->localPosToWorld(i, btVector3(0, 0, 0)));
  return MakePose(R_WK, p_WK - R_WK * link_com_L_[static_cast<std::size_t>(i)]);
}

Vec3 VehicleMultibody::p_WLcm(int i) const {
  return FromBt(mb_->localPosToWorld(i, btVector3(0, 0, 0)));
}

double VehicleMultibody::total_mass_kg() const {
  double m = mb_->getBaseMass();
  for (double mi : link_mass_) m += mi;
  return m;
}

Vec3 VehicleMultibody::system_com_W() const {
  Vec3 sum = mb_->getBaseMass() * FromBt(mb_->getBasePos());
  for (int i = 0; i < 4; ++i) sum += link_mass_[static_cast<std::size_t>(i)] * p_WLcm(i);
  return sum / total_mass_kg();
}

Vec3 VehicleMultibody::system_momentum_W() const {
  btVector3 omega[5];
  btVector3 vel[5];
  mb_->compTreeLinkVelocities(omega, vel);  // in each body's own frame
  Vec3 p = mb_->getBaseMass() * FromBt(mb_->getBaseVel());
  for (int i = 0; i < 4; ++i) {
    const Vec3 v_W = FromBt(mb_->localDirToWorld(i, vel[i + 1]));
    p += link_mass_[static_cast<std::size_t>(i)] * v_W;
  }
  return p;
}

void VehicleMultibody::AddForceAtBodyPoint_W(const Vec3& f_W, const Vec3& p_B) {
  const Pose3 X = X_WB();
  const Vec3 r_CP_W = X.linear() * (p_B - X_BBt_.translation());
  mb_->addBaseForce(ToBt(f_W));
  mb_->addBaseTorque(ToBt(Vec3(r_CP_W.cross(f_W))));
}

void VehicleMultibody::AddWrenchAtBodyOrigin_B(const Vec6& wrench_B) {
  const Mat3 R_WB = X_WB().linear();
  const Vec3 f_W = R_WB * wrench_B.head<3>();
  const Vec3 r_CBo_W = R_WB * (-X_BBt_.translation());
  mb_->addBaseForce(ToBt(f_W));
  mb_->addBaseTorque(ToBt(Vec3(R_WB * wrench_B.tail<3>() + r_CBo_W.cross(f_W))));
}

void VehicleMultibody::AddLinkForce_W(int i, const Vec3& f_W) { mb_->addLinkForce(i, ToBt(f_W)); }

}  // namespace valvesim
