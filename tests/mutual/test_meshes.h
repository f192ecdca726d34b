#pragma once
// Input meshes shared by the mutual tests' store panelling checks: the faces of a closed slab
// fin built from rectangular sections, and the sample Eglin store's import.
#include <filesystem>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "geometry/import.h"
#include "geometry/mesh.h"

namespace storesep::mutual_test {

// The triangles of a closed slab whose vertices are n rectangular sections of 4 corners each
// (vertex 4 i + c, corners in order round the section): the sides between consecutive
// sections and the two end caps. Sets m.F; m.V must hold the 4 n vertices.
inline void setSlabFaces(geometry::TriMesh& m, int n) {
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i + 1 < n; ++i)
    for (int c = 0; c < 4; ++c) {
      const int a = 4 * i + c, b = 4 * i + (c + 1) % 4;
      f.emplace_back(a, b, b + 4);
      f.emplace_back(a, b + 4, a + 4);
    }
  const int l = 4 * (n - 1);
  for (const Eigen::Vector3i& cap : {Eigen::Vector3i(0, 2, 1), Eigen::Vector3i(0, 3, 2), Eigen::Vector3i(l, l + 1, l + 2),
                                     Eigen::Vector3i(l, l + 2, l + 3)})
    f.push_back(cap);
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (std::size_t k = 0; k < f.size(); ++k) m.F.row(static_cast<Eigen::Index>(k)) = f[k].transpose();
}

// models/eglin_wpfs/geometry/eglin_store.obj imported as two store components, "store_body"
// and "store_fins", in store axes about the CG (the OBJ's nose at x = 0, CG 1.417 m behind).
inline std::vector<geometry::Component> importEglinStore() {
  geometry::GeometryCase gc;
  geometry::MeshFileSpec f;
  f.path = std::filesystem::path(STORESEP_SOURCE_DIR) / "models/eglin_wpfs/geometry/eglin_store.obj";
  f.written_as = "eglin_store.obj";
  f.offset_m = Eigen::Vector3d(1.417, 0, 0);
  gc.files.push_back(f);
  for (const auto& [name, pattern] : {std::pair{"store_body", "store_body"}, std::pair{"store_fins", "store_fin*"}}) {
    geometry::ComponentSpec c;
    c.name = name;
    c.pattern = pattern;
    c.role = geometry::Role::Store;
    gc.components.push_back(c);
  }
  return geometry::importGeometry(gc);
}

}  // namespace storesep::mutual_test
