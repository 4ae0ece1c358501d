// The C++ side of carcase's geometry kernel, called from Rust through the cxx bridge in
// src/kernel/ffi.rs. Exact predicates and the Delaunay tetrahedralisation come from CGAL's
// Epick kernel; candidate searches from Embree 3; the half-edge IO cross-check from
// OpenMesh; the reconstruction baselines from CGAL. Every function that can throw is
// declared `-> Result` on the Rust side.
#pragma once

#include <cstdint>
#include <memory>

#include "rust/cxx.h"

namespace carcase {

struct P3;
struct Tri;
struct OmMesh;
struct SurfaceOut;
struct CellsOut;

// predicates.cpp ---------------------------------------------------------------------------
int32_t orient3d(const P3& a, const P3& b, const P3& c, const P3& d);
bool collinear3(const P3& a, const P3& b, const P3& c);
// CGAL's coplanar_orientation: for s in the plane of p, q, r (not on one line), 1 when s lies
// on r's side of the line pq, 0 on it, -1 across it.
int32_t coplanar_side(const P3& p, const P3& q, const P3& r, const P3& s);
// The flip of the diagonal ab of the quadrilateral a c b d, when the four lie in one plane and
// c, d on either side of ab: 1 when it is strictly convex, -1 when a and b lie on one side
// of cd; otherwise (off a plane, or a degenerate case) 0.
int32_t flip_in_plane(const P3& a, const P3& b, const P3& c, const P3& d);
// The split of the triangle a b c at p, in its plane: 1 when p is strictly inside it, -1 when
// it is strictly beyond the line of an edge; otherwise (off the plane, or on a line) 0.
int32_t split_in_plane(const P3& a, const P3& b, const P3& c, const P3& p);
// Whether the edge a b, its faces' opposite corners c and d, is a strictly convex flat
// quadrilateral's diagonal with d strictly inside the circle through a, b, c.
bool flat_flip_is_lawson(const P3& a, const P3& b, const P3& c, const P3& d);
bool segment_meets_triangle(const P3& a, const P3& b, const Tri& t);
bool triangles_meet_improperly(const Tri& t, const Tri& f);
int64_t first_improper_contact(const Tri& t, rust::Slice<const Tri> candidates);

// mesh_index.cpp ---------------------------------------------------------------------------
// Opaque to Rust; the Embree state lives in Impl so this header stays free of Embree.
class MeshIndex {
 public:
  struct Impl;
  explicit MeshIndex(std::unique_ptr<Impl> impl);
  ~MeshIndex();
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};
std::unique_ptr<MeshIndex> new_mesh_index(rust::Slice<const P3> vertices,
                                          rust::Slice<const uint32_t> faces);
void index_box_query(const MeshIndex& index, const P3& lo, const P3& hi,
                     rust::Vec<uint32_t>& out);
void index_segment_query(const MeshIndex& index, const P3& a, const P3& b,
                         rust::Vec<uint32_t>& out);
size_t index_face_count(const MeshIndex& index);

// openmesh_io.cpp --------------------------------------------------------------------------
OmMesh openmesh_read(rust::Str path);
void openmesh_write(rust::Str path, rust::Slice<const P3> vertices,
                    rust::Slice<const uint32_t> faces);

// baselines_*.cpp --------------------------------------------------------------------------
SurfaceOut advancing_front(rust::Slice<const P3> points);
SurfaceOut alpha_shape(rust::Slice<const P3> points);
SurfaceOut convex_hull(rust::Slice<const P3> points);

// delaunay.cpp -----------------------------------------------------------------------------
CellsOut delaunay_cells(rust::Slice<const P3> points);
CellsOut delaunay_cells_epick(rust::Slice<const P3> points);
// The sign of the in-sphere determinant of CGAL's side_of_oriented_sphere for p, q, r, s, t:
// in the fixed-width integers the Delaunay uses first (2 when the points do not fit them),
// and from Epick itself, for the tests that hold the one to the other.
int32_t side_of_sphere_fixed(const P3& p, const P3& q, const P3& r, const P3& s, const P3& t);
int32_t side_of_sphere_epick(const P3& p, const P3& q, const P3& r, const P3& s, const P3& t);

}  // namespace carcase
