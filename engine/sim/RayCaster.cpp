#include "sim/RayCaster.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <cmath>
#include <limits>

namespace traverse::sim {

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // Per face: unit normal (xyz) and offset (w) of its plane, n . x = w, in double.
  std::vector<Eigen::Vector4d> planes;
  std::vector<unsigned> faceOf;  // Embree primitive -> face
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

namespace {

// Embree wants the triangle buffers filled in place: two triangles per rectangle, one per
// triangle face; `faceOf` maps each Embree primitive back to its face.
void fillGeometry(RTCGeometry geometry, const SceneMesh& mesh, std::vector<unsigned>& faceOf) {
  const std::size_t faces = mesh.quads.size();
  faceOf.clear();
  faceOf.reserve(mesh.triangleCount());
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), faces * 4));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.triangleCount()));
  for (std::size_t q = 0; q < faces; ++q) {
    const auto& quad = mesh.quads[q];
    const Eigen::Vector3d corners[4] = {quad.corner, quad.corner + quad.edgeU,
                                        quad.corner + quad.edgeU + quad.edgeV,
                                        quad.corner + quad.edgeV};
    for (int c = 0; c < 4; ++c) {
      for (int k = 0; k < 3; ++k) v[(q * 4 + c) * 3 + k] = static_cast<float>(corners[c][k]);
    }
    const auto base = static_cast<unsigned>(q * 4);
    const unsigned tri[6] = {base, base + 1, base + 2, base, base + 2, base + 3};
    const unsigned triangle[3] = {base, base + 1, base + 3};
    const unsigned* first = quad.triangle ? triangle : tri;
    for (int t = 0; t < (quad.triangle ? 1 : 2); ++t) {
      for (int k = 0; k < 3; ++k) idx[faceOf.size() * 3 + k] = first[t * 3 + k];
      faceOf.push_back(static_cast<unsigned>(q));
    }
  }
}

void toRtc(const Ray& r, RTCRayHit& rh) {
  rh.ray.org_x = r.origin.x();
  rh.ray.org_y = r.origin.y();
  rh.ray.org_z = r.origin.z();
  rh.ray.dir_x = r.direction.x();
  rh.ray.dir_y = r.direction.y();
  rh.ray.dir_z = r.direction.z();
  rh.ray.tnear = r.minRange;
  rh.ray.tfar = r.maxRange;
  rh.ray.time = 0.0f;
  rh.ray.mask = std::numeric_limits<unsigned>::max();
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// Embree's kernels differ by instruction set (SSE2, AVX2, AVX-512 round differently), so its
// distance and normal are only used to know which triangle was hit: both are recomputed from
// the quad's plane in double, the same on every x86-64 CPU. Otherwise a texel boundary or a
// range quantum flips with the CPU (whole simulated images differed between AVX2 and AVX-512).
Hit fromRtc(const RTCRayHit& rh, const Ray& ray, const std::vector<Eigen::Vector4d>& planes,
             const std::vector<unsigned>& faceOf) {
  Hit h;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;
  h.face = faceOf[rh.hit.primID];
  const Eigen::Vector4d& plane = planes[h.face];
  const Eigen::Vector3d n = plane.head<3>();
  const double along = n.dot(ray.direction.cast<double>());
  const double t = (plane.w() - n.dot(ray.origin.cast<double>())) / along;
  // A ray grazing the plane: the division is ill-conditioned; keep Embree's distance.
  h.distance = std::abs(along) > 1e-6 && t >= 0 ? static_cast<float>(t) : rh.ray.tfar;
  h.normal = n.cast<float>();
  return h;
}

}  // namespace

RayCaster::RayCaster(const SceneMesh& mesh) : mesh_(mesh), impl_(std::make_unique<Impl>()) {}

RayCaster::~RayCaster() = default;

Result<std::unique_ptr<RayCaster>> RayCaster::create(const SceneMesh& mesh) {
  std::unique_ptr<RayCaster> caster(new RayCaster(mesh));
  auto& impl = *caster->impl_;
  // Embree's own threads are not used: callers cast from their own workers.
  std::string config = "threads=1";
  if (const char* isa = std::getenv("TRAVERSE_EMBREE_ISA"); isa && *isa) {
    config += std::string(",isa=") + isa;
  }
  impl.device = rtcNewDevice(config.c_str());
  if (!impl.device) return Error::unsupported("the Embree ray tracer could not start on this CPU");
  impl.scene = rtcNewScene(impl.device);
  rtcSetSceneBuildQuality(impl.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(impl.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  fillGeometry(geometry, caster->mesh_, impl.faceOf);
  impl.planes.reserve(caster->mesh_.quads.size());
  for (const auto& q : caster->mesh_.quads) {
    const Eigen::Vector3d n = q.normal();
    impl.planes.emplace_back(n.x(), n.y(), n.z(), n.dot(q.corner));
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(impl.scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(impl.scene);
  if (rtcGetDeviceError(impl.device) != RTC_ERROR_NONE) {
    return Error::unsupported("the Embree ray tracer failed to build the scene");
  }
  return caster;
}

void RayCaster::cast(const Ray* rays, Hit* hits, std::size_t count) const {
  constexpr std::size_t kBatch = 256;
  alignas(64) RTCRayHit batch[kBatch];
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (std::size_t begin = 0; begin < count; begin += kBatch) {
    const std::size_t n = std::min(kBatch, count - begin);
    for (std::size_t i = 0; i < n; ++i) toRtc(rays[begin + i], batch[i]);
    rtcIntersect1M(impl_->scene, &context, batch, static_cast<unsigned>(n), sizeof(RTCRayHit));
    for (std::size_t i = 0; i < n; ++i) {
      hits[begin + i] = fromRtc(batch[i], rays[begin + i], impl_->planes, impl_->faceOf);
    }
  }
  if (crowd_.empty()) return;
  for (std::size_t i = 0; i < count; ++i) {
    const Ray& r = rays[i];
    if (std::isnan(r.time)) continue;
    Hit& h = hits[i];
    const float far = h.hit() ? std::min(h.distance, r.maxRange) : r.maxRange;
    const auto p = crowd_.intersect(r.origin, r.direction, r.minRange, far, r.time);
    if (!p.hit() || (h.hit() && p.distance >= h.distance)) continue;
    h.distance = p.distance;
    h.person = p.person;
    h.face = 0;
    h.normal = p.normal;
  }
}

std::vector<Hit> RayCaster::cast(const std::vector<Ray>& rays) const {
  std::vector<Hit> hits(rays.size());
  cast(rays.data(), hits.data(), rays.size());
  return hits;
}

Hit RayCaster::cast(const Ray& ray) const {
  Hit h;
  cast(&ray, &h, 1);
  return h;
}

bool RayCaster::occluded(const Eigen::Vector3f& from, const Eigen::Vector3f& to,
                         float margin) const {
  const Eigen::Vector3f d = to - from;
  const float length = d.norm();
  if (length <= 2 * margin) return false;
  RTCRay ray;
  const Eigen::Vector3f u = d / length;
  ray.org_x = from.x();
  ray.org_y = from.y();
  ray.org_z = from.z();
  ray.dir_x = u.x();
  ray.dir_y = u.y();
  ray.dir_z = u.z();
  ray.tnear = margin;
  ray.tfar = length - margin;
  ray.time = 0;
  ray.mask = std::numeric_limits<unsigned>::max();
  ray.id = 0;
  ray.flags = 0;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1(impl_->scene, &context, &ray);
  return ray.tfar < 0.0f;  // Embree sets tfar to -inf on a hit
}

}  // namespace traverse::sim
