#pragma once
// The renderer's scene content, independent of OpenGL: the bodies (meshes in their own
// frames, with what they hang on and how they look) and their poses in W for a SceneState.
//   panel (P): face rectangle at z_P = 0 with the template texture, box behind it (+z_P),
//              a support post down to the seabed;
//   valve k (V_k): stem from the cross-bar centre to the face (+z_V), cross-bar along x_V,
//              a nut at the face;
//   vehicle (B): the Girona500's three hulls and the arm's base housing;
//   arm links L1..L4 (A, core/arm_kinematics.hpp) and the two jaws (E, opening along y_E);
//   seabed (W): a textured plane at z_W = camera.seabed_depth_m.
#include <opencv2/core.hpp>
#include <vector>

#include "core/scenario.hpp"
#include "core/scene.hpp"
#include "vision/mesh.hpp"

namespace valvesim {

enum class Anchor { kWorld, kPanel, kValve, kBody, kArmLink, kJaw };
enum class Material { kPlain, kPanelTexture, kSeabedTexture };

struct SceneObject {
  Mesh mesh;  // in the anchor's frame (a jaw: in E, before its opening offset)
  Anchor anchor = Anchor::kWorld;
  int index = 0;  // valve k, arm link 0..3 (L1..L4), jaw side -1 / +1
  Material material = Material::kPlain;
  Vec3 rgb = Vec3::Ones();  // albedo for kPlain, linear 0..1
  Eigen::Vector2d uv_scale = Eigen::Vector2d::Ones();
};

/// Every body of the scene, from the scenario's geometry.
std::vector<SceneObject> BuildSceneObjects(const Scenario& scenario);

/// Per-frame poses of the anchors, computed once per SceneState.
struct AnchorPoses {
  Pose3 X_WP;
  Pose3 X_WB;
  std::vector<Pose3> X_WV;    // per valve
  std::array<Pose3, 5> X_WL;  // L1..L4 and E
  double jaw_gap_m = 0.0;
};

/// Fills `poses` (reusing its storage) for `scene`.
void ComputeAnchorPoses(const Scenario& scenario, const SceneState& scene, AnchorPoses* poses);

/// Pose in W of an object's mesh frame.
Pose3 ObjectPose_W(const SceneObject& object, const AnchorPoses& poses, double jaw_thickness_m);

/// Jaw plate thickness along y_E, m.
inline constexpr double kJawThickness_m = 0.008;

/// Deterministic sand texture (BGR 8UC3, size x size px) tiling every kSeabedTile_m.
cv::Mat GenerateSeabedTexture(int size_px);
inline constexpr double kSeabedTile_m = 2.5;

}  // namespace valvesim
