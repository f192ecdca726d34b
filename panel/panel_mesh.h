#pragma once
// The singularity-panel model of the aircraft (and, for mutual interference, the store):
// what panelling produces and the panel method consumes. Shared by panel/'s CGAL panelling
// and its Eigen solver, so it depends on neither.
//
// Frame: aircraft body axes (x forward, y starboard, z down), metres.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/mesh.h"

namespace storesep::panel {

// #P x 4 node indices per panel; a triangle has -1 as its 4th index. Nodes run
// counter-clockwise seen from the flow side, so the right-hand normal points into the flow.
using PanelIndices = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;

// How the panel method treats a component's panels.
enum class SurfaceKind {
  ThickClosed,  // closed body: sources + doublets, Dirichlet condition (Morino)
  ThinOpen,     // open sheet (a thin wing, a plate): doublets only, Neumann condition
};

struct PanelComponent {
  std::string name;
  geometry::Role role = geometry::Role::Other;
  SurfaceKind kind = SurfaceKind::ThickClosed;
  bool closed = true;  // watertight (a half model's cut at y = 0 counts as closed)
};

// One edge on a trailing edge, shared by the upper and the lower surface panels. The wake
// shed from it carries the doublet strength mu_upper - mu_lower (Kutta condition,
// Katz & Plotkin 12.x / VSAERO). For a thin sheet upper == lower's sheet panel: set
// lower_panel = -1.
struct TrailingEdgeSegment {
  int node_a = -1, node_b = -1;  // edge a -> b, in PanelMesh::nodes
  int upper_panel = -1;
  int lower_panel = -1;
};

// Wake panels: constant-strength doublet quads shed downstream from trailing-edge segments.
// Each wake panel belongs to one segment and carries its strength.
struct Wake {
  Eigen::MatrixX3d nodes;            // #W_nodes x 3
  PanelIndices panels;               // #W x 4
  std::vector<int> segment_of_panel; // index into PanelMesh::trailing_edges
};

struct PanelMesh {
  Eigen::MatrixX3d nodes;                 // #N x 3
  PanelIndices panels;                    // #P x 4
  std::vector<int> component_of_panel;    // #P, index into components
  std::vector<PanelComponent> components;
  std::vector<TrailingEdgeSegment> trailing_edges;
  Wake wake;
  // A half model: the geometry holds y >= 0 only, and the solver adds the mirror image in
  // y = 0 (its influence, with mirrored normals and reversed node order).
  bool symmetric_y0 = false;
  // Panels of inlet entry faces (a thick component's face closing the intake): the solver
  // treats them as plugged (a wall) or swallowing the case's mass-flow ratio
  // ([panel_method] inlet). Empty: no inlet face.
  std::vector<int> inlet_face_panels;
  // Panels of an open (separated) flat base of a thick body, e.g. a store's blunt base: no
  // source (sigma = 0), so the free stream's normal velocity passes through them and the
  // outer flow leaves the base edge as if the body went on downstream as a constant-area
  // stream tube, as the separated base flow and slender-body theory have it, instead of
  // turning round the sharp base corner into a sink disk (a wall base). Why this matters at
  // high subsonic Mach numbers: docs/mutual-interference.md (M 0.95 and the base). Empty: none.
  std::vector<int> open_base_panels;
  // Provenance when overlapping components were trimmed into one closed body
  // ([panelling] trim): `components` are then the closed bodies the solver sees (a wing,
  // pylon, inlet and fuselage that overlap make one body), and `parts` the case's
  // components, with part_of_panel (#P) naming the part each panel lies on (roles,
  // per-component reports, trailing-edge detection). Filled by the panelling for every
  // mesh it makes (an untrimmed component is its own part); empty elsewhere, meaning
  // parts == components.
  std::vector<PanelComponent> parts;
  std::vector<int> part_of_panel;

  int panelCount() const { return static_cast<int>(panels.rows()); }
  bool isTriangle(int p) const { return panels(p, 3) < 0; }
  // The case component (part) of panel p: part_of_panel when filled, else the component.
  const PanelComponent& partOfPanel(int p) const {
    return part_of_panel.empty() ? components[component_of_panel[p]] : parts[part_of_panel[p]];
  }
};

}  // namespace storesep::panel
