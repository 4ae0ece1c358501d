// The Delaunay tetrahedralisation that the sculpted carcase starts from
// (src/recon/sculpt.rs): CGAL's exact-predicate Delaunay, handed over as plain arrays.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "carcase/cpp/fixed_insphere.h"
#include "carcase/cpp/kernel.h"
#include "carcase/src/kernel/ffi.rs.h"

namespace carcase {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// The fixed-width sign of CGAL's in-sphere test, none where the points do not fit.
std::optional<int> fixed_side(const K::Point_3& p, const K::Point_3& q, const K::Point_3& r,
                              const K::Point_3& s, const K::Point_3& t) {
  auto xyz = [](const K::Point_3& a) { return std::array<double, 3>{a.x(), a.y(), a.z()}; };
  const auto a = xyz(p), b = xyz(q), c = xyz(r), d = xyz(s), e = xyz(t);
  return fixed::side_of_oriented_sphere(a.data(), b.data(), c.data(), d.data(), e.data());
}

// The in-sphere test after Epick's semi-static filter: exact in fixed-width integers where
// the points fit them (fixed_insphere.h), else Epick's own predicate (intervals, then Mpzf).
// Both are exact, so the triangulation is the one Epick builds, only sooner. Epick's interval
// stage is skipped: where the semi-static filter fails (nearly cospherical points: 40 % of
// the tests on a 100k-point sphere, 1 % or less on CGAL's scans) the integers cost less than
// the intervals (the sphere's carcase stage 1.65 s with intervals first, 1.23 s without).
struct Exact_side_of_oriented_sphere {
  using result_type = CGAL::Oriented_side;
  CGAL::Oriented_side operator()(const K::Point_3& p, const K::Point_3& q, const K::Point_3& r,
                                 const K::Point_3& s, const K::Point_3& t) const {
    if (const auto sign = fixed_side(p, q, r, s, t))
      return static_cast<CGAL::Oriented_side>(*sign);
    return K::Side_of_oriented_sphere_3()(p, q, r, s, t);
  }
};

// CGAL's static filter template takes the predicate it falls back on from this base.
struct Filter_base {
  using Point_3 = K::Point_3;
  using Side_of_oriented_sphere_3 = Exact_side_of_oriented_sphere;
};

// Epick, with that in-sphere test.
struct Traits : K {
  using Side_of_oriented_sphere_3 =
      CGAL::internal::Static_filters_predicates::Side_of_oriented_sphere_3<Filter_base>;
  Side_of_oriented_sphere_3 side_of_oriented_sphere_3_object() const { return {}; }
};

K::Point_3 point(const P3& a) { return {a.x, a.y, a.z}; }

}  // namespace
}  // namespace carcase

// CGAL walks to a new point's cell in floating point first, then exactly from there, for
// Epick alone: Traits must ask for it too, or the walk is slower and the cells come out in
// another order than Epick's (the same tetrahedralisation, but the sculpted start depends on
// the order: the 1M sphere's mesh differed).
template <>
struct CGAL::Triangulation_structural_filtering_traits<carcase::Traits> {
  using Use_structural_filtering_tag = CGAL::Tag_true;
};

namespace carcase {

namespace {

// The cells under geometric traits Gt: Traits for the product, Epick for the test that Traits
// changes nothing.
template <class Gt>
CellsOut cells_under(rust::Slice<const P3> points) {
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, Gt>;
  using Cb = CGAL::Triangulation_cell_base_with_info_3<uint32_t, Gt>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
  using Dt = CGAL::Delaunay_triangulation_3<Gt, Tds>;
  std::vector<std::pair<typename Dt::Point, uint32_t>> pts;
  pts.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    pts.emplace_back(typename Dt::Point(points[i].x, points[i].y, points[i].z),
                     static_cast<uint32_t>(i));
  // CGAL sorts the points along a Hilbert curve before inserting them.
  Dt dt(pts.begin(), pts.end());
  if (dt.dimension() < 3) throw std::invalid_argument("all points are coplanar");
  constexpr uint32_t outside = UINT32_MAX;
  uint32_t id = 0;
  for (auto c = dt.all_cells_begin(); c != dt.all_cells_end(); ++c)
    c->info() = dt.is_infinite(c) ? outside : id++;
  CellsOut out;
  out.cells.reserve(4 * static_cast<size_t>(id));
  out.neighbors.reserve(4 * static_cast<size_t>(id));
  // Finite cells are positively oriented, and vertex i is opposite facet i.
  for (auto c = dt.finite_cells_begin(); c != dt.finite_cells_end(); ++c)
    for (int i = 0; i < 4; ++i) {
      out.cells.push_back(c->vertex(i)->info());
      out.neighbors.push_back(c->neighbor(i)->info());
    }
  return out;
}

}  // namespace

CellsOut delaunay_cells(rust::Slice<const P3> points) { return cells_under<Traits>(points); }

CellsOut delaunay_cells_epick(rust::Slice<const P3> points) { return cells_under<K>(points); }

int32_t side_of_sphere_fixed(const P3& p, const P3& q, const P3& r, const P3& s, const P3& t) {
  const auto sign = fixed_side(point(p), point(q), point(r), point(s), point(t));
  return sign ? *sign : 2;
}

int32_t side_of_sphere_epick(const P3& p, const P3& q, const P3& r, const P3& s, const P3& t) {
  const auto side =
      K::Side_of_oriented_sphere_3()(point(p), point(q), point(r), point(s), point(t));
  return static_cast<int32_t>(side);
}

}  // namespace carcase
