//! The cxx bridge: the raw C++ API of cpp/kernel.h. Only src/kernel/ uses it; everything
//! else goes through the safe wrappers beside this file.

#[cxx::bridge(namespace = "carcase")]
pub(crate) mod bridge {
    /// A point as the C++ side sees it.
    #[derive(Clone, Copy, Debug, PartialEq)]
    struct P3 {
        x: f64,
        y: f64,
        z: f64,
    }

    /// A triangle with the mesh vertex ids of its corners (ids decide which contacts are
    /// allowed between two triangles of one mesh).
    #[derive(Clone, Copy, Debug)]
    struct Tri {
        a: P3,
        b: P3,
        c: P3,
        ia: u32,
        ib: u32,
        ic: u32,
    }

    /// A mesh read by OpenMesh, with its own counts.
    struct OmMesh {
        positions: Vec<P3>,
        triangles: Vec<u32>,
        vertices: usize,
        polygons: usize,
        edges: usize,
        boundary_edges: usize,
        non_manifold_vertices: usize,
        isolated_vertices: usize,
    }

    /// The faces a baseline reconstruction produced, and the parameter it chose (alpha).
    struct SurfaceOut {
        triangles: Vec<u32>,
        parameter: f64,
    }

    /// A Delaunay tetrahedralisation's finite cells, four entries per cell: the vertex ids
    /// (positively oriented), and for each the cell across the facet opposite it
    /// (`u32::MAX`: outside the convex hull).
    struct CellsOut {
        cells: Vec<u32>,
        neighbors: Vec<u32>,
    }

    unsafe extern "C++" {
        include!("carcase/cpp/kernel.h");

        fn orient3d(a: &P3, b: &P3, c: &P3, d: &P3) -> i32;
        fn collinear3(a: &P3, b: &P3, c: &P3) -> bool;
        fn coplanar_side(p: &P3, q: &P3, r: &P3, s: &P3) -> i32;
        fn flip_in_plane(a: &P3, b: &P3, c: &P3, d: &P3) -> i32;
        fn split_in_plane(a: &P3, b: &P3, c: &P3, p: &P3) -> i32;
        fn flat_flip_is_lawson(a: &P3, b: &P3, c: &P3, d: &P3) -> bool;
        fn segment_meets_triangle(a: &P3, b: &P3, t: &Tri) -> Result<bool>;
        fn triangles_meet_improperly(t: &Tri, f: &Tri) -> Result<bool>;
        fn first_improper_contact(t: &Tri, candidates: &[Tri]) -> Result<i64>;

        type MeshIndex;
        fn new_mesh_index(vertices: &[P3], faces: &[u32]) -> Result<UniquePtr<MeshIndex>>;
        fn index_box_query(index: &MeshIndex, lo: &P3, hi: &P3, out: &mut Vec<u32>);
        fn index_segment_query(index: &MeshIndex, a: &P3, b: &P3, out: &mut Vec<u32>);
        fn index_face_count(index: &MeshIndex) -> usize;

        fn openmesh_read(path: &str) -> Result<OmMesh>;
        fn openmesh_write(path: &str, vertices: &[P3], faces: &[u32]) -> Result<()>;

        fn advancing_front(points: &[P3]) -> Result<SurfaceOut>;
        fn alpha_shape(points: &[P3]) -> Result<SurfaceOut>;
        fn convex_hull(points: &[P3]) -> Result<SurfaceOut>;

        fn delaunay_cells(points: &[P3]) -> Result<CellsOut>;
        // Tests only: the Delaunay under plain Epick and its in-sphere stages, to check the
        // product's against them.
        #[allow(dead_code)]
        fn delaunay_cells_epick(points: &[P3]) -> Result<CellsOut>;
        #[allow(dead_code)]
        fn side_of_sphere_fixed(p: &P3, q: &P3, r: &P3, s: &P3, t: &P3) -> i32;
        #[allow(dead_code)]
        fn side_of_sphere_epick(p: &P3, q: &P3, r: &P3, s: &P3, t: &P3) -> i32;
    }
}

// SAFETY: a committed Embree scene is immutable and Embree documents its queries as safe to
// run from many threads at once; MeshIndex has no other state.
unsafe impl Send for bridge::MeshIndex {}
// SAFETY: as above; every C++ method taking `&MeshIndex` only reads.
unsafe impl Sync for bridge::MeshIndex {}
