// An Embree 3 BVH over a triangle mesh, for finding the faces a segment or a new triangle
// may touch. Embree works in float and its robust mode is not watertight, so the box query
// is deliberately conservative (an enlarged sphere around the box, whose leaves' faces are
// then kept by their float boxes, rounded outwards) and every answer is only a candidate:
// the exact predicates in predicates.cpp decide.
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>
#include <stdexcept>
#include <vector>

#include "carcase/cpp/kernel.h"
#include "carcase/src/kernel/ffi.rs.h"

namespace carcase {
namespace {

RTCDevice shared_device() {
  static std::once_flag once;
  static RTCDevice device = nullptr;
  std::call_once(once, [] { device = rtcNewDevice(nullptr); });
  if (!device) throw std::runtime_error("Embree: rtcNewDevice failed");
  return device;
}

struct QueryContext {
  RTCIntersectContext base;  // must come first: Embree hands back a pointer to it
  std::vector<uint32_t>* hits;
};

void collect_hit(const RTCFilterFunctionNArguments* args) {
  auto* ctx = reinterpret_cast<QueryContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    ctx->hits->push_back(RTCHitN_primID(args->hit, args->N, i));
    args->valid[i] = 0;  // reject, so traversal goes on to every other hit
  }
}

// A box query: the faces in the sphere's leaves, kept only if their boxes meet the query
// box (both rounded outwards, so no face whose exact box meets it is dropped).
struct BoxQuery {
  const float* boxes;  // per face: lo x y z, hi x y z
  float lo[3], hi[3];
  rust::Vec<uint32_t>* hits;  // the caller's: no buffer of our own to fill and copy out
};

bool collect_prim(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<BoxQuery*>(args->userPtr);
  const float* b = q->boxes + 6 * static_cast<size_t>(args->primID);
  for (int k = 0; k < 3; ++k)
    if (b[k] > q->hi[k] || b[3 + k] < q->lo[k]) return false;
  q->hits->push_back(args->primID);
  return false;
}

float down(double x) { return std::nextafter(static_cast<float>(x), -INFINITY); }
float up(double x) { return std::nextafter(static_cast<float>(x), INFINITY); }

}  // namespace

struct MeshIndex::Impl {
  Impl(rust::Slice<const P3> vertices, rust::Slice<const uint32_t> faces)
      : n_faces_(faces.size() / 3) {
    if (faces.size() % 3 != 0) throw std::invalid_argument("face array length not a multiple of 3");
    for (uint32_t v : faces)
      if (v >= vertices.size()) throw std::invalid_argument("face index out of range");
    // Centre the coordinates before rounding to float so the rounding error is relative to
    // the mesh's size, not to its distance from the origin.
    double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (const P3& p : vertices) {
      const double c[3] = {p.x, p.y, p.z};
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], c[k]);
        hi[k] = std::max(hi[k], c[k]);
      }
    }
    double diag2 = 0;
    for (int k = 0; k < 3; ++k) {
      centre_[k] = vertices.empty() ? 0.0 : 0.5 * (lo[k] + hi[k]);
      if (!vertices.empty()) diag2 += (hi[k] - lo[k]) * (hi[k] - lo[k]);
    }
    slack_ = 1e-5 * std::sqrt(diag2) + 1e-30;

    scene_ = rtcNewScene(shared_device());
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
    if (n_faces_ > 0) {
      RTCGeometry geom = rtcNewGeometry(shared_device(), RTC_GEOMETRY_TYPE_TRIANGLE);
      auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
          geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 4 * sizeof(float),
          vertices.size()));
      for (size_t i = 0; i < vertices.size(); ++i) {
        vb[4 * i + 0] = static_cast<float>(vertices[i].x - centre_[0]);
        vb[4 * i + 1] = static_cast<float>(vertices[i].y - centre_[1]);
        vb[4 * i + 2] = static_cast<float>(vertices[i].z - centre_[2]);
        vb[4 * i + 3] = 0.f;
      }
      auto* ib = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
          geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), n_faces_));
      std::copy(faces.begin(), faces.end(), ib);
      // Each face's box, centred like the vertices, rounded outwards to float.
      boxes_.resize(6 * n_faces_);
      for (size_t f = 0; f < n_faces_; ++f) {
        for (int k = 0; k < 3; ++k) {
          double lo = INFINITY, hi = -INFINITY;
          for (int i = 0; i < 3; ++i) {
            const P3& p = vertices[faces[3 * f + i]];
            const double c = (k == 0 ? p.x : k == 1 ? p.y : p.z) - centre_[k];
            lo = std::min(lo, c);
            hi = std::max(hi, c);
          }
          boxes_[6 * f + k] = down(lo);
          boxes_[6 * f + 3 + k] = up(hi);
        }
      }
      rtcSetGeometryIntersectFilterFunction(geom, collect_hit);
      rtcCommitGeometry(geom);
      rtcAttachGeometry(scene_, geom);
      rtcReleaseGeometry(geom);
    }
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(shared_device()) != RTC_ERROR_NONE)
      throw std::runtime_error("Embree: building the BVH failed");
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() { rtcReleaseScene(scene_); }

  void box_query(const P3& lo, const P3& hi, rust::Vec<uint32_t>& out) const {
    if (n_faces_ == 0) return;
    const double c[3] = {0.5 * (lo.x + hi.x) - centre_[0], 0.5 * (lo.y + hi.y) - centre_[1],
                         0.5 * (lo.z + hi.z) - centre_[2]};
    const double h[3] = {0.5 * (hi.x - lo.x), 0.5 * (hi.y - lo.y), 0.5 * (hi.z - lo.z)};
    const double r = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    RTCPointQuery q;
    q.x = static_cast<float>(c[0]);
    q.y = static_cast<float>(c[1]);
    q.z = static_cast<float>(c[2]);
    q.radius = static_cast<float>(r * (1 + 1e-5) + slack_);
    q.time = 0.f;
    RTCPointQueryContext ctx;
    rtcInitPointQueryContext(&ctx);
    // The box grown by the slack that covers the centring's rounding, then rounded
    // outwards: no face whose exact box meets the query box is dropped.
    BoxQuery box{boxes_.data(), {}, {}, &out};
    const double grow = slack_ + 1e-8 * r;
    const double blo[3] = {lo.x, lo.y, lo.z}, bhi[3] = {hi.x, hi.y, hi.z};
    for (int k = 0; k < 3; ++k) {
      box.lo[k] = down(blo[k] - centre_[k] - grow);
      box.hi[k] = up(bhi[k] - centre_[k] + grow);
    }
    rtcPointQuery(scene_, &q, &ctx, collect_prim, &box);
  }

  void segment_query(const P3& a, const P3& b, rust::Vec<uint32_t>& out) const {
    if (n_faces_ == 0) return;
    std::vector<uint32_t> hits;
    QueryContext ctx;
    rtcInitIntersectContext(&ctx.base);
    ctx.hits = &hits;
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(a.x - centre_[0]);
    rh.ray.org_y = static_cast<float>(a.y - centre_[1]);
    rh.ray.org_z = static_cast<float>(a.z - centre_[2]);
    rh.ray.dir_x = static_cast<float>(b.x - a.x);
    rh.ray.dir_y = static_cast<float>(b.y - a.y);
    rh.ray.dir_z = static_cast<float>(b.z - a.z);
    rh.ray.tnear = 0.f;
    rh.ray.tfar = 1.f;
    rh.ray.time = 0.f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &ctx.base, &rh);
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    for (uint32_t f : hits) out.push_back(f);
  }

  size_t faces() const { return n_faces_; }

  RTCScene scene_ = nullptr;
  size_t n_faces_;
  std::vector<float> boxes_;
  double centre_[3] = {0, 0, 0};
  double slack_ = 0;
};

MeshIndex::MeshIndex(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MeshIndex::~MeshIndex() = default;

std::unique_ptr<MeshIndex> new_mesh_index(rust::Slice<const P3> vertices,
                                          rust::Slice<const uint32_t> faces) {
  return std::make_unique<MeshIndex>(std::make_unique<MeshIndex::Impl>(vertices, faces));
}

void index_box_query(const MeshIndex& index, const P3& lo, const P3& hi,
                     rust::Vec<uint32_t>& out) {
  index.impl().box_query(lo, hi, out);
}

void index_segment_query(const MeshIndex& index, const P3& a, const P3& b,
                         rust::Vec<uint32_t>& out) {
  index.impl().segment_query(a, b, out);
}

size_t index_face_count(const MeshIndex& index) { return index.impl().faces(); }

}  // namespace carcase
