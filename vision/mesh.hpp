#pragma once
// Triangle meshes on the CPU, built in a body's own frame M (metres), for the renderer to
// upload once. Vertices carry a normal (in M) and a texture coordinate.
#include <array>
#include <cstdint>
#include <vector>

#include "core/frames.hpp"

namespace valvesim {

struct MeshVertex {
  std::array<float, 3> p_M;
  std::array<float, 3> n_M;
  std::array<float, 2> uv;
};

struct Mesh {
  std::vector<MeshVertex> vertices;
  std::vector<std::uint32_t> indices;  // triangles, counter-clockwise seen from outside
};

/// Box of `size_m` (x, y, z extents) centred at X_MBox's origin, axes along X_MBox's.
/// Without its -z face when !with_minus_z (a face another surface always covers: nothing to
/// rasterise).
void AppendBox(Mesh* mesh, const Pose3& X_MBox, const Vec3& size_m, bool with_minus_z = true);

/// Box of square cross-section `width_m` from point a to point b (in M); nothing if a == b.
void AppendBar(Mesh* mesh, const Vec3& a_M, const Vec3& b_M, double width_m);

/// Closed cylinder of `radius_m` along X_MCyl's z axis, from z = 0 to z = length_m.
void AppendCylinder(Mesh* mesh, const Pose3& X_MCyl, double radius_m, double length_m,
                    int segments);

/// Rectangle in M's z = z_m plane spanning [x0, x1] x [y0, y1], normal -z, texture coordinate
/// (0, 0) at (x0, y0) and (u_max, v_max) at (x1, y1); split into cells_x x cells_y quads (for
/// lighting computed per vertex to follow the lamp's cone and the distance over it).
void AppendRectangleZ(Mesh* mesh, double x0, double y0, double x1, double y1, double z_m,
                      double u_max, double v_max, int cells_x = 1, int cells_y = 1);

}  // namespace valvesim
