#include "compressor/meso/periodic_tracer.h"

#include <cmath>
#include <limits>

namespace brt {
namespace {

// Cells a ray may cross before it is declared escaped: grazing rays in a thin shell can
// travel far, but beyond this they carry no measurable light.
constexpr int kMaxCells = 256;

}  // namespace

PeriodicTracer::PeriodicTracer(const TriangleMesh& tile) : mesh_(tile), scene_(device_) {
  scene_.add_triangles(tile, nullptr);
  scene_.commit("building the meso-structure tile");
  const Bounds b = bounds_of(tile);
  bottom_ = b.lo.y - 1e-4;
  top_ = b.hi.y + 1e-4;
}

bool PeriodicTracer::intersect(Vec3 o, Vec3 d, TileHit& hit) const {
  double cx = std::floor(o.x), cz = std::floor(o.z);
  for (int step = 0; step < kMaxCells; ++step) {
    // Distance to the cell's boundary and to the shell's top or bottom.
    double t_exit = std::numeric_limits<double>::infinity();
    int axis = -1;
    if (d.x != 0) {
      const double t = ((d.x > 0 ? cx + 1 : cx) - o.x) / d.x;
      if (t < t_exit) t_exit = t, axis = 0;
    }
    if (d.z != 0) {
      const double t = ((d.z > 0 ? cz + 1 : cz) - o.z) / d.z;
      if (t < t_exit) t_exit = t, axis = 2;
    }
    if (d.y != 0) {
      const double t = ((d.y > 0 ? top_ : bottom_) - o.y) / d.y;
      if (t < t_exit) t_exit = t, axis = 1;
    }
    t_exit = std::max(0.0, t_exit);
    RTCRayHit r{};
    r.ray.org_x = static_cast<float>(o.x - cx);
    r.ray.org_y = static_cast<float>(o.y);
    r.ray.org_z = static_cast<float>(o.z - cz);
    r.ray.dir_x = static_cast<float>(d.x);
    r.ray.dir_y = static_cast<float>(d.y);
    r.ray.dir_z = static_cast<float>(d.z);
    r.ray.tfar = static_cast<float>(t_exit * (1 + 1e-6) + 1e-7);
    r.ray.mask = 0xFFFFFFFFu;
    r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene_.get(), &context, &r);
    if (r.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      const std::uint32_t* tri = &mesh_.indices[3 * r.hit.primID];
      const Vec3 p0 = mesh_.position(tri[0]), p1 = mesh_.position(tri[1]), p2 = mesh_.position(tri[2]);
      const double b1 = r.hit.u, b2 = r.hit.v;
      hit.position = (1 - b1 - b2) * p0 + b1 * p1 + b2 * p2 + Vec3{cx, 0, cz};
      hit.geometric_normal = normalized(cross(p1 - p0, p2 - p0));
      hit.normal = hit.geometric_normal;
      if (!mesh_.normals.empty()) {
        const Vec3 n = (1 - b1 - b2) * mesh_.normal(tri[0]) + b1 * mesh_.normal(tri[1]) + b2 * mesh_.normal(tri[2]);
        if (length(n) > 0) hit.normal = normalized(n);
      }
      return true;
    }
    if (axis == 1 || axis < 0) return false;  // left the shell
    o = o + t_exit * d;
    if (axis == 0)
      cx += d.x > 0 ? 1 : -1;
    else
      cz += d.z > 0 ? 1 : -1;
  }
  return false;
}

bool PeriodicTracer::occluded(Vec3 origin, Vec3 direction) const {
  TileHit hit;
  return intersect(origin, direction, hit);
}

}  // namespace brt
