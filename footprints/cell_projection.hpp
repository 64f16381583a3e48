// Cell projection: the screen footprint of one rectilinear cell, split into convex polygons
// inside which every pixel's ray enters through one front face and leaves through one back face
// (Wilhelms & Van Gelder, "A coherent projection approach for direct volume rendering",
// SIGGRAPH 1991). We overlay projected front and back faces by convex clipping of every
// (front, back) pair instead of W&VG's case table, which also serves perspective views.
#pragma once

#include <array>
#include <vector>

#include "pipeline/camera.hpp"

namespace dvrdiff::footprints {

// Faces of a cell: face = 2 * axis + side, side 0 at box.lo[axis], 1 at box.hi[axis]; that is
// 0 = -x, 1 = +x, 2 = -y, 3 = +y, 4 = -z, 5 = +z.
inline constexpr int kCellFaces = 6;

// How a face is seen from the camera. EdgeOn faces (zero projected area) are neither front
// nor back.
enum class FaceSide { Front, Back, EdgeOn };

struct ScreenPoint {
  double x = 0, y = 0;  // pixels, y = 0 at the top, pixel centres at k + 0.5
};

// The quantities a polygon vertex carries. Depths are distances along the vertex's own
// Camera::ray (from the eye plane for parallel views, from the eye for perspective).
struct ProjectedVertex {
  double x = 0, y = 0;              // pixels
  double t_front = 0, t_back = 0;   // entry and exit along the ray; t_back >= t_front
  double s_front = 0, s_back = 0;   // trilinear scalar at the entry and exit points
  double thickness() const noexcept { return t_back - t_front; }  // world units
};

struct ProjectedPolygon {
  std::vector<ProjectedVertex> vertices;  // convex, positive signed_area (see below)
  int front_face = -1, back_face = -1;    // face indices, see kCellFaces
};

// How `face` of `cell` is seen from `camera` (a plane test against the view direction for
// parallel views, against the eye for perspective ones). Parallel: edge-on when its share
// |d_a| / e_a of the projected area is at most 1e-12 of the largest face's.
FaceSide classify_face(const Camera& camera, const Box& cell, int face) noexcept;

// The screen position of a world point and its depth (t along the ray through it). Perspective
// points on or behind the eye plane give depth <= 0 and an unspecified position.
struct ScreenDepth {
  ScreenPoint p;
  double depth = 0;
};
ScreenDepth project_point(const Camera& camera, const Vec3d& world) noexcept;

// The convex hull of the 8 projected corners, positive signed_area; empty when the
// cell is degenerate or (perspective) reaches the eye plane.
std::vector<ScreenPoint> silhouette(const Camera& camera, const Box& cell);

// The decomposition. Corner scalars are in order i + 2j + 4k (i, j, k = 0 at lo, 1 at hi).
// The polygons tile the silhouette; polygons of zero area are dropped. Returns nothing for a
// cell with an empty extent, or a perspective cell that reaches the eye plane (which has no
// bounded projection; a renderer must ray-cast it instead).
std::vector<ProjectedPolygon> project_cell(const Camera& camera, const Box& cell,
                                           const std::array<float, 8>& corner_scalars);

// The number of regions W&VG's classification gives a parallel view along `direction` of a
// cell with edge lengths `extent` (docs/formulas.md §7, there for a cube). With m_a =
// |direction_a| / extent_a: 1 when two m_a are zero (an axis view); 3 when one is (2 if the
// other two tie); 6 when the two largest tie; 7 otherwise. An m_a below 1e-12 of the largest
// counts as zero, and m_a within 1e-9 as tied. project_cell gives this many polygons.
int parallel_region_count(const Vec3d& direction, const Vec3d& extent = {1, 1, 1}) noexcept;

// Shoelace area of a simple polygon in pixel coordinates (pixels^2). Positive means
// counter-clockwise in (x, y), which looks clockwise on a y-down screen.
double signed_area(const std::vector<ScreenPoint>& polygon) noexcept;

}  // namespace dvrdiff::footprints
