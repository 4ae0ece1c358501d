// Exact geometric predicates (CGAL Epick: filtered, exact on double input). These decide
// every validity question in carcase; floats elsewhere only find candidates.
//
// Contact rule: two triangles of one mesh may meet only in the convex hull of the vertices
// they share (nothing, a vertex, or an edge). Any other contact is an intersection.
#include <array>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include "carcase/cpp/kernel.h"
#include "carcase/src/kernel/ffi.rs.h"

namespace carcase {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Segment = K::Segment_3;
using Triangle = K::Triangle_3;

Point pt(const P3& p) { return Point(p.x, p.y, p.z); }

struct Corners {
  std::array<Point, 3> p;
  std::array<uint32_t, 3> id;
};

Corners corners(const Tri& t) {
  return {{pt(t.a), pt(t.b), pt(t.c)}, {t.ia, t.ib, t.ic}};
}

// Rotates the corners so that the shared vertices come first, in the order given by `order`.
Corners rotated(const Corners& t, const std::array<int, 3>& order) {
  Corners r;
  for (int i = 0; i < 3; ++i) {
    r.p[i] = t.p[order[i]];
    r.id[i] = t.id[order[i]];
  }
  return r;
}

// Is `s`, coplanar with triangle (v, y, z), inside the closed angle of the triangle at v?
bool in_closed_angle(const Point& v, const Point& y, const Point& z, const Point& s) {
  if (CGAL::orientation(v, y, z, s) != CGAL::COPLANAR) return false;
  return CGAL::coplanar_orientation(v, y, z, s) != CGAL::NEGATIVE &&
         CGAL::coplanar_orientation(v, z, y, s) != CGAL::NEGATIVE;
}

// Triangles (v, b, c) and (v, y, z) sharing only v: they meet elsewhere iff an edge opposite
// v meets the other triangle, or an edge at v runs into the other triangle's angle at v.
bool shared_vertex_overlap(const Corners& t, const Corners& f) {
  const Point &v = t.p[0], &b = t.p[1], &c = t.p[2];
  const Point &y = f.p[1], &z = f.p[2];
  const Triangle tt(v, b, c), ft(f.p[0], y, z);
  if (CGAL::do_intersect(Segment(b, c), ft)) return true;
  if (CGAL::do_intersect(Segment(y, z), tt)) return true;
  return in_closed_angle(v, y, z, b) || in_closed_angle(v, y, z, c) ||
         in_closed_angle(v, b, c, y) || in_closed_angle(v, b, c, z);
}

// Triangles (a, b, c) and (a, b, d) sharing the edge ab: they overlap iff coplanar with c
// and d on the same side of ab.
bool shared_edge_overlap(const Corners& t, const Corners& f) {
  const Point &a = t.p[0], &b = t.p[1], &c = t.p[2], &d = f.p[2];
  if (CGAL::orientation(a, b, c, d) != CGAL::COPLANAR) return false;
  return CGAL::coplanar_orientation(a, b, c, d) != CGAL::NEGATIVE;
}

bool degenerate(const Corners& t) { return CGAL::collinear(t.p[0], t.p[1], t.p[2]); }

bool meet_improperly(const Corners& t, const Corners& f) {
  if (degenerate(t) || degenerate(f)) return true;
  std::array<int, 3> tin{}, fin{};  // positions of shared vertices in t and f
  int shared = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (t.id[i] == f.id[j]) {
        tin[shared] = i;
        fin[shared] = j;
        ++shared;
      }
  switch (shared) {
    case 0:
      return CGAL::do_intersect(Triangle(t.p[0], t.p[1], t.p[2]),
                                Triangle(f.p[0], f.p[1], f.p[2]));
    case 1: {
      const int i = tin[0], j = fin[0];
      return shared_vertex_overlap(rotated(t, {i, (i + 1) % 3, (i + 2) % 3}),
                                   rotated(f, {j, (j + 1) % 3, (j + 2) % 3}));
    }
    case 2: {
      const int ti = 3 - tin[0] - tin[1], fj = 3 - fin[0] - fin[1];
      return shared_edge_overlap(rotated(t, {tin[0], tin[1], ti}),
                                 rotated(f, {fin[0], fin[1], fj}));
    }
    default:
      return true;  // the same three vertices twice is a duplicate face
  }
}

}  // namespace

int32_t orient3d(const P3& a, const P3& b, const P3& c, const P3& d) {
  return static_cast<int32_t>(CGAL::orientation(pt(a), pt(b), pt(c), pt(d)));
}

bool collinear3(const P3& a, const P3& b, const P3& c) {
  return CGAL::collinear(pt(a), pt(b), pt(c));
}

int32_t coplanar_side(const P3& p, const P3& q, const P3& r, const P3& s) {
  return static_cast<int32_t>(CGAL::coplanar_orientation(pt(p), pt(q), pt(r), pt(s)));
}

int32_t flip_in_plane(const P3& a, const P3& b, const P3& c, const P3& d) {
  const Point pa = pt(a), pb = pt(b), pc = pt(c), pd = pt(d);
  // The orientation is filtered: off a plane it is decided in floats, and nothing more is
  // computed. coplanar_orientation needs its first three points off one line.
  if (CGAL::orientation(pa, pb, pc, pd) != CGAL::COPLANAR || CGAL::collinear(pa, pb, pc) ||
      CGAL::collinear(pc, pd, pa) || CGAL::coplanar_orientation(pa, pb, pc, pd) != CGAL::NEGATIVE) {
    return 0;
  }
  switch (CGAL::coplanar_orientation(pc, pd, pa, pb)) {
    case CGAL::NEGATIVE:
      return 1;
    case CGAL::POSITIVE:
      return -1;
    default:
      return 0;
  }
}

int32_t split_in_plane(const P3& a, const P3& b, const P3& c, const P3& p) {
  const Point pa = pt(a), pb = pt(b), pc = pt(c), pp = pt(p);
  if (CGAL::orientation(pa, pb, pc, pp) != CGAL::COPLANAR || CGAL::collinear(pa, pb, pc)) {
    return 0;
  }
  const std::array<CGAL::Orientation, 3> side = {CGAL::coplanar_orientation(pa, pb, pc, pp),
                                                 CGAL::coplanar_orientation(pb, pc, pa, pp),
                                                 CGAL::coplanar_orientation(pc, pa, pb, pp)};
  for (auto o : side) {
    if (o == CGAL::NEGATIVE) return -1;
  }
  for (auto o : side) {
    if (o != CGAL::POSITIVE) return 0;
  }
  return 1;
}

bool flat_flip_is_lawson(const P3& a, const P3& b, const P3& c, const P3& d) {
  // flip_in_plane has checked that a, b, c are off one line, which the circle needs.
  return flip_in_plane(a, b, c, d) == 1 &&
         CGAL::coplanar_side_of_bounded_circle(pt(a), pt(b), pt(c), pt(d)) == CGAL::ON_BOUNDED_SIDE;
}

bool segment_meets_triangle(const P3& a, const P3& b, const Tri& t) {
  return CGAL::do_intersect(Segment(pt(a), pt(b)), Triangle(pt(t.a), pt(t.b), pt(t.c)));
}

bool triangles_meet_improperly(const Tri& t, const Tri& f) {
  return meet_improperly(corners(t), corners(f));
}

int64_t first_improper_contact(const Tri& t, rust::Slice<const Tri> candidates) {
  const Corners ct = corners(t);
  for (size_t i = 0; i < candidates.size(); ++i)
    if (meet_improperly(ct, corners(candidates[i]))) return static_cast<int64_t>(i);
  return -1;
}

}  // namespace carcase
