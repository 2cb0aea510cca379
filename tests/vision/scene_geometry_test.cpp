// The renderer's scene content: meshes wound so that back-face culling is safe.
#include "vision/scene_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vision/vision_test_support.hpp"

namespace valvesim {
namespace {

using namespace valvesim::testing;

Vec3 P(const MeshVertex& v) { return Vec3(v.p_M[0], v.p_M[1], v.p_M[2]); }
Vec3 N(const MeshVertex& v) { return Vec3(v.n_M[0], v.n_M[1], v.n_M[2]); }

TEST(SceneGeometry, EveryTriangleIsCounterClockwiseSeenFromItsNormal) {
  // The renderer culls back faces: a triangle wound against its normal would vanish.
  const Scenario s = VisionScenario();
  int triangles = 0;
  for (const SceneObject& o : BuildSceneObjects(s)) {
    const Mesh& m = o.mesh;
    ASSERT_EQ(m.indices.size() % 3, 0u);
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
      const MeshVertex& a = m.vertices[m.indices[i]];
      const MeshVertex& b = m.vertices[m.indices[i + 1]];
      const MeshVertex& c = m.vertices[m.indices[i + 2]];
      const Vec3 winding = (P(b) - P(a)).cross(P(c) - P(a));
      if (winding.norm() < 1e-12) continue;  // degenerate (none expected)
      EXPECT_GT(winding.dot(N(a) + N(b) + N(c)), 0.0)
          << "anchor " << static_cast<int>(o.anchor) << " index " << o.index << " triangle "
          << i / 3;
      ++triangles;
    }
  }
  EXPECT_GT(triangles, 500);
}

TEST(SceneGeometry, TheFaceIsAGridWhoseTextureFollowsThePosition) {
  // Lit per vertex, the face needs cells a few cm wide; the texture must still map linearly.
  const Scenario s = VisionScenario();
  for (const SceneObject& o : BuildSceneObjects(s)) {
    if (o.material != Material::kPanelTexture) continue;
    const Mesh& m = o.mesh;
    EXPECT_GE(m.indices.size() / 6, static_cast<std::size_t>(std::floor(s.panel.width_m / 0.05) *
                                                             std::floor(s.panel.height_m / 0.05)));
    for (const MeshVertex& v : m.vertices) {
      EXPECT_NEAR(v.uv[0], (v.p_M[0] + s.panel.width_m / 2) / s.panel.width_m, 1e-6);
      EXPECT_NEAR(v.uv[1], (v.p_M[1] + s.panel.height_m / 2) / s.panel.height_m, 1e-6);
      EXPECT_EQ(v.p_M[2], 0.0f);
    }
    return;
  }
  FAIL() << "no textured face";
}

TEST(SceneGeometry, ABoxCanLeaveOutItsMinusZFace) {
  Mesh closed, open;
  AppendBox(&closed, Pose3::Identity(), Vec3(0.8, 0.5, 0.1));
  AppendBox(&open, Pose3::Identity(), Vec3(0.8, 0.5, 0.1), false);
  EXPECT_EQ(closed.indices.size(), 36u);
  EXPECT_EQ(open.indices.size(), 30u);
  for (const MeshVertex& v : open.vertices) EXPECT_NE(N(v).z(), -1.0f);
}

}  // namespace
}  // namespace valvesim
