#include "vision/scene_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/arm_kinematics.hpp"
#include "core/rng.hpp"

namespace valvesim {
namespace {

const Vec3 kPanelBody(0.55, 0.45, 0.12);
const Vec3 kSteel(0.62, 0.63, 0.66);
const Vec3 kHandle(0.55, 0.07, 0.05);
const Vec3 kHull(0.85, 0.62, 0.08);
const Vec3 kArm(0.22, 0.23, 0.25);
const Vec3 kJaw(0.45, 0.46, 0.48);

SceneObject Object(Anchor anchor, int index, const Vec3& rgb) {
  SceneObject o;
  o.anchor = anchor;
  o.index = index;
  o.rgb = rgb;
  return o;
}

/// Rotation whose z axis is `z` (any x, y).
Mat3 AlongZ(const Vec3& z) {
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  Mat3 R;
  R.col(2) = z.normalized();
  R.col(0) = helper.cross(R.col(2)).normalized();
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

void AddPanel(const Scenario& s, std::vector<SceneObject>* out) {
  const PanelParams& p = s.panel;
  SceneObject face = Object(Anchor::kPanel, 0, Vec3::Ones());
  face.material = Material::kPanelTexture;
  // Lit per vertex: cells of about 5 cm, a few degrees of the lamp's cone from 0.5 m.
  AppendRectangleZ(&face.mesh, -p.width_m / 2, -p.height_m / 2, p.width_m / 2, p.height_m / 2, 0.0,
                   1.0, 1.0, std::max(1, static_cast<int>(std::ceil(p.width_m / 0.05))),
                   std::max(1, static_cast<int>(std::ceil(p.height_m / 0.05))));
  out->push_back(std::move(face));
  SceneObject body = Object(Anchor::kPanel, 0, kPanelBody);
  // 1 mm behind the textured face, so the two never fight for depth; its front, always behind
  // the face, is left out.
  AppendBox(&body.mesh, MakePose(Mat3::Identity(), Vec3(0, 0, p.depth_m / 2 + 0.001)),
            Vec3(p.width_m, p.height_m, p.depth_m - 0.002), false);
  const double post_top = p.height_m / 2;
  const double post_len = s.camera.seabed_depth_m - (p.position_W_m.z() + post_top);
  if (post_len > 0.0) {
    AppendBox(&body.mesh,
              MakePose(Mat3::Identity(), Vec3(0, post_top + post_len / 2, p.depth_m / 2)),
              Vec3(0.1, post_len, 0.1));
  }
  out->push_back(std::move(body));
}

void AddValves(const Scenario& s, std::vector<SceneObject>* out) {
  const PanelParams& p = s.panel;
  for (int k = 0; k < static_cast<int>(p.valves.size()); ++k) {
    SceneObject stem = Object(Anchor::kValve, k, kSteel);
    AppendCylinder(&stem.mesh, Pose3::Identity(), 0.008, p.stem_length_m, 16);
    AppendCylinder(&stem.mesh, MakePose(Mat3::Identity(), Vec3(0, 0, p.stem_length_m - 0.012)),
                   0.02, 0.012, 6);
    out->push_back(std::move(stem));
    SceneObject bar = Object(Anchor::kValve, k, kHandle);
    AppendCylinder(&bar.mesh, MakePose(AlongZ(Vec3::UnitX()), Vec3(-p.crossbar_length_m / 2, 0, 0)),
                   p.crossbar_diameter_m / 2, p.crossbar_length_m, 16);
    out->push_back(std::move(bar));
  }
}

void AddVehicle(const Scenario& s, std::vector<SceneObject>* out) {
  SceneObject hull = Object(Anchor::kBody, 0, kHull);
  const Mat3 along_x = AlongZ(Vec3::UnitX());
  // Lower hull (pressure housing) and the two upper hulls (floats), B frame, m.
  AppendCylinder(&hull.mesh, MakePose(along_x, Vec3(-0.7, 0.0, 0.36)), 0.16, 1.25, 24);
  AppendCylinder(&hull.mesh, MakePose(along_x, Vec3(-0.7, -0.3, -0.22)), 0.13, 1.3, 24);
  AppendCylinder(&hull.mesh, MakePose(along_x, Vec3(-0.7, 0.3, -0.22)), 0.13, 1.3, 24);
  out->push_back(std::move(hull));
  SceneObject base = Object(Anchor::kBody, 0, kArm);
  AppendBox(&base.mesh, MakePose(Mat3::Identity(), s.arm.mount_position_B_m - Vec3(0.05, 0, 0.04)),
            Vec3(0.14, 0.14, 0.08));
  out->push_back(std::move(base));
}

void AddArm(const Scenario& s, std::vector<SceneObject>* out) {
  const ArmParams& a = s.arm;
  const std::array<Vec3, 4> next = {a.elevation_offset_m, a.elbow_offset_m, a.roll_offset_m,
                                    a.tool_offset_m};
  for (int i = 0; i < 4; ++i) {
    SceneObject link = Object(Anchor::kArmLink, i, kArm);
    if (i < 3) {
      AppendBar(&link.mesh, Vec3::Zero(), next[static_cast<std::size_t>(i)], 0.055);
      // The joint housing at the link's origin, about its joint axis.
      const Vec3 axis = (i == 0) ? Vec3::UnitZ() : Vec3::UnitY();
      AppendCylinder(&link.mesh, MakePose(AlongZ(axis), -0.035 * axis), 0.04, 0.07, 16);
    } else {
      // Wrist and palm up to the jaws' root.
      const double root = a.tool_offset_m.z() - 0.6 * a.gripper.jaw_length_m;
      AppendCylinder(&link.mesh, Pose3::Identity(), 0.032, std::max(root, 0.005), 16);
      AppendBox(&link.mesh, MakePose(Mat3::Identity(), Vec3(0, 0, root)),
                Vec3(0.03, a.gripper.open_width_m + 2 * kJawThickness_m, 0.012));
    }
    out->push_back(std::move(link));
  }
  for (int side : {-1, 1}) {
    SceneObject jaw = Object(Anchor::kJaw, side, kJaw);
    const double L = a.gripper.jaw_length_m;
    AppendBox(&jaw.mesh, MakePose(Mat3::Identity(), Vec3(0, 0, -0.1 * L)),
              Vec3(0.014, kJawThickness_m, L));
    out->push_back(std::move(jaw));
  }
}

void AddSeabed(const Scenario& s, std::vector<SceneObject>* out) {
  SceneObject bed = Object(Anchor::kWorld, 0, Vec3::Ones());
  bed.material = Material::kSeabedTexture;
  const double half = 40.0;
  const Vec3 c = s.panel.position_W_m;
  const double n = 2 * half / kSeabedTile_m;
  AppendRectangleZ(&bed.mesh, c.x() - half, c.y() - half, c.x() + half, c.y() + half,
                   s.camera.seabed_depth_m, n, n);
  out->push_back(std::move(bed));
}

}  // namespace

std::vector<SceneObject> BuildSceneObjects(const Scenario& scenario) {
  std::vector<SceneObject> objects;
  AddSeabed(scenario, &objects);
  AddPanel(scenario, &objects);
  AddValves(scenario, &objects);
  AddVehicle(scenario, &objects);
  AddArm(scenario, &objects);
  return objects;
}

void ComputeAnchorPoses(const Scenario& s, const SceneState& scene, AnchorPoses* poses) {
  poses->X_WP = s.panel.X_WP();
  poses->X_WB = scene.X_WB;
  poses->X_WV.resize(s.panel.valves.size());
  for (std::size_t k = 0; k < s.panel.valves.size(); ++k) {
    const double angle = k < scene.valve_angle_rad.size()
                             ? scene.valve_angle_rad[k]
                             : DegToRad(s.panel.valves[k].initial_angle_deg);
    poses->X_WV[k] = poses->X_WP * s.panel.X_PV(static_cast<int>(k), angle);
  }
  const std::array<Pose3, 5> X_AL = ArmLinkPoses_A(s.arm, scene.q_arm);
  const Pose3 X_WA = scene.X_WB * X_BA(s.arm);
  for (std::size_t i = 0; i < X_AL.size(); ++i) poses->X_WL[i] = X_WA * X_AL[i];
  poses->jaw_gap_m = scene.jaw_gap_m;
}

Pose3 ObjectPose_W(const SceneObject& o, const AnchorPoses& poses, double jaw_thickness_m) {
  switch (o.anchor) {
    case Anchor::kWorld:
      return Pose3::Identity();
    case Anchor::kPanel:
      return poses.X_WP;
    case Anchor::kValve:
      return poses.X_WV[static_cast<std::size_t>(o.index)];
    case Anchor::kBody:
      return poses.X_WB;
    case Anchor::kArmLink:
      return poses.X_WL[static_cast<std::size_t>(o.index)];
    case Anchor::kJaw: {
      const double y = o.index * (poses.jaw_gap_m / 2 + jaw_thickness_m / 2);
      return poses.X_WL[4] * MakePose(Mat3::Identity(), Vec3(0, y, 0));
    }
  }
  return Pose3::Identity();
}

cv::Mat GenerateSeabedTexture(int size_px) {
  Rng rng(0x5eabed, "seabed_texture");
  cv::Mat field(size_px, size_px, CV_32F, cv::Scalar(0));
  // Octaves of periodic value noise (wrapping, so the tile repeats seamlessly).
  for (int cells = 4; cells <= size_px / 4; cells *= 2) {
    cv::Mat coarse(cells, cells, CV_32F);
    for (int r = 0; r < cells; ++r) {
      for (int c = 0; c < cells; ++c) coarse.at<float>(r, c) = float(rng.Uniform(-1.0, 1.0));
    }
    cv::Mat wrapped;
    cv::copyMakeBorder(coarse, wrapped, 2, 2, 2, 2, cv::BORDER_WRAP);
    cv::Mat up;
    const double k = static_cast<double>(size_px) / cells;
    cv::resize(wrapped, up, cv::Size(), k, k, cv::INTER_CUBIC);
    const int off = static_cast<int>(std::lround(2 * k));
    field +=
        up(cv::Rect(off, off, size_px, size_px)) * (18.0 * std::sqrt(cells / 4.0) / cells * 4.0);
  }
  cv::Mat tex(size_px, size_px, CV_8UC3);
  for (int r = 0; r < size_px; ++r) {
    for (int c = 0; c < size_px; ++c) {
      const float v = field.at<float>(r, c);
      tex.at<cv::Vec3b>(r, c) =
          cv::Vec3b(cv::saturate_cast<uchar>(105 + v), cv::saturate_cast<uchar>(135 + v),
                    cv::saturate_cast<uchar>(150 + v * 1.1));
    }
  }
  for (int i = 0; i < 220; ++i) {  // pebbles and shells
    const cv::Point centre(static_cast<int>(rng.UniformIndex(static_cast<std::uint64_t>(size_px))),
                           static_cast<int>(rng.UniformIndex(static_cast<std::uint64_t>(size_px))));
    const int r = 2 + static_cast<int>(rng.UniformIndex(6));
    const int shade = static_cast<int>(rng.Uniform(40.0, 210.0));
    cv::ellipse(tex, centre, cv::Size(r, std::max(1, r * 2 / 3)), rng.Uniform(0.0, 180.0), 0, 360,
                cv::Scalar(shade - 10, shade, shade + 5), cv::FILLED, cv::LINE_AA);
  }
  return tex;
}

}  // namespace valvesim
