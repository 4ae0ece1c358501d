// The Delaunay tetrahedralisation that the sculpted carcase starts from
// (src/recon/sculpt.rs): CGAL's exact-predicate Delaunay, handed over as plain arrays.
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <stdexcept>
#include <utility>
#include <vector>

#include "carcase/cpp/kernel.h"
#include "carcase/src/kernel/ffi.rs.h"

namespace carcase {

CellsOut delaunay_cells(rust::Slice<const P3> points) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K>;
  using Cb = CGAL::Triangulation_cell_base_with_info_3<uint32_t, K>;
  using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
  using Dt = CGAL::Delaunay_triangulation_3<K, Tds>;
  std::vector<std::pair<Dt::Point, uint32_t>> pts;
  pts.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    pts.emplace_back(Dt::Point(points[i].x, points[i].y, points[i].z), static_cast<uint32_t>(i));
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

}  // namespace carcase
