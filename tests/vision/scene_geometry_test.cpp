// The renderer's scene content: meshes wound so that back-face culling is safe.
#include "vision/scene_geometry.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace valvesim
