#include "vision/mesh.hpp"

#include <algorithm>
#include <cmath>

namespace valvesim {
namespace {

std::array<float, 3> F3(const Vec3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

void Quad(Mesh* m, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& n) {
  const auto base = static_cast<std::uint32_t>(m->vertices.size());
  const std::array<Vec3, 4> p = {a, b, c, d};
  const std::array<std::array<float, 2>, 4> uv = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (int i = 0; i < 4; ++i) m->vertices.push_back({F3(p[i]), F3(n), uv[i]});
  for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m->indices.push_back(base + i);
}

}  // namespace

void AppendBox(Mesh* mesh, const Pose3& X, const Vec3& size_m, bool with_minus_z) {
  const Vec3 h = size_m / 2.0;
  auto P = [&](double sx, double sy, double sz) {
    return Vec3(X * Vec3(sx * h.x(), sy * h.y(), sz * h.z()));
  };
  const Mat3& R = X.linear();
  Quad(mesh, P(1, -1, -1), P(1, 1, -1), P(1, 1, 1), P(1, -1, 1), R.col(0));
  Quad(mesh, P(-1, -1, -1), P(-1, -1, 1), P(-1, 1, 1), P(-1, 1, -1), -R.col(0));
  Quad(mesh, P(-1, 1, -1), P(-1, 1, 1), P(1, 1, 1), P(1, 1, -1), R.col(1));
  Quad(mesh, P(-1, -1, -1), P(1, -1, -1), P(1, -1, 1), P(-1, -1, 1), -R.col(1));
  Quad(mesh, P(-1, -1, 1), P(1, -1, 1), P(1, 1, 1), P(-1, 1, 1), R.col(2));
  if (with_minus_z) Quad(mesh, P(-1, -1, -1), P(-1, 1, -1), P(1, 1, -1), P(1, -1, -1), -R.col(2));
}

void AppendBar(Mesh* mesh, const Vec3& a_M, const Vec3& b_M, double width_m) {
  const Vec3 d = b_M - a_M;
  const double len = d.norm();
  if (len < 1e-9) return;
  const Vec3 z = d / len;
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = helper.cross(z).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  AppendBox(mesh, MakePose(R, (a_M + b_M) / 2.0), Vec3(width_m, width_m, len));
}

void AppendCylinder(Mesh* mesh, const Pose3& X, double radius_m, double length_m, int segments) {
  const Mat3& R = X.linear();
  const auto base = static_cast<std::uint32_t>(mesh->vertices.size());
  for (int i = 0; i <= segments; ++i) {
    const double a = 2.0 * kPi * i / segments;
    const Vec3 n(std::cos(a), std::sin(a), 0.0);
    for (double z : {0.0, length_m}) {
      const Vec3 p = X * Vec3(radius_m * n.x(), radius_m * n.y(), z);
      mesh->vertices.push_back(
          {F3(p), F3(R * n), {static_cast<float>(i) / segments, static_cast<float>(z / length_m)}});
    }
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t k = base + 2u * static_cast<std::uint32_t>(i);
    for (std::uint32_t j : {k, k + 2, k + 1, k + 1, k + 2, k + 3}) mesh->indices.push_back(j);
  }
  for (double z : {0.0, length_m}) {  // caps: a fan around the axis
    const Vec3 n = R * Vec3(0.0, 0.0, z > 0.0 ? 1.0 : -1.0);
    const auto centre = static_cast<std::uint32_t>(mesh->vertices.size());
    mesh->vertices.push_back({F3(X * Vec3(0.0, 0.0, z)), F3(n), {0.5f, 0.5f}});
    for (int i = 0; i <= segments; ++i) {
      const double a = 2.0 * kPi * i / segments;
      const Vec3 p = X * Vec3(radius_m * std::cos(a), radius_m * std::sin(a), z);
      mesh->vertices.push_back({F3(p), F3(n), {0.5f, 0.5f}});
    }
    for (int i = 0; i < segments; ++i) {  // counter-clockwise seen from outside
      const auto s = static_cast<std::uint32_t>(i);
      const std::uint32_t a = centre + 1 + s, b = centre + 2 + s;
      for (std::uint32_t j : {centre, z > 0.0 ? a : b, z > 0.0 ? b : a}) mesh->indices.push_back(j);
    }
  }
}

void AppendRectangleZ(Mesh* mesh, double x0, double y0, double x1, double y1, double z_m,
                      double u_max, double v_max, int cells_x, int cells_y) {
  const auto base = static_cast<std::uint32_t>(mesh->vertices.size());
  const std::array<float, 3> n = {0.0f, 0.0f, -1.0f};
  const int nx = std::max(1, cells_x);
  const int ny = std::max(1, cells_y);
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const double fx = static_cast<double>(i) / nx;
      const double fy = static_cast<double>(j) / ny;
      mesh->vertices.push_back({F3(Vec3(x0 + fx * (x1 - x0), y0 + fy * (y1 - y0), z_m)),
                                n,
                                {static_cast<float>(fx * u_max), static_cast<float>(fy * v_max)}});
    }
  }
  const auto row = static_cast<std::uint32_t>(nx + 1);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const std::uint32_t a =
          base + static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
      const std::uint32_t b = a + 1, c = a + row + 1, d = a + row;
      // Counter-clockwise seen from -z (the side the normal points to).
      for (std::uint32_t k : {a, c, b, a, d, c}) mesh->indices.push_back(k);
    }
  }
}

}  // namespace valvesim
