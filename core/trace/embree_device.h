#pragma once
// Owning handles for Embree 3 devices and scenes, with Embree's errors turned into
// brt::Error (Embree reports them through a callback, which must not throw).
#include <embree3/rtcore.h>

#include <limits>
#include <mutex>
#include <string>

#include "core/geometry/triangle_mesh.h"

namespace brt {

class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  RTCDevice get() const { return device_; }
  // Throws brt::Error with Embree's message if Embree reported an error since the last
  // check; `what` says what was being done.
  void check(const std::string& what);

 private:
  static void on_error(void* user, RTCError code, const char* message);
  RTCDevice device_;
  std::mutex mutex_;
  std::string error_;
};

class EmbreeScene {
 public:
  explicit EmbreeScene(EmbreeDevice& device);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  RTCScene get() const { return scene_; }
  // Copies the mesh into a new triangle geometry; returns its geometry id.
  unsigned add_triangles(const TriangleMesh& mesh, void* user_data);
  void commit(const std::string& what);
  // The largest coordinate magnitude of the committed scene's bounds (1 when empty).
  double scale() const;

 private:
  EmbreeDevice& device_;
  RTCScene scene_;
};

// A ray for rtcIntersect1/rtcOccluded1 from o along d up to t_max (infinite at or above
// float's largest value), no hit yet.
RTCRayHit make_ray(Vec3 o, Vec3 d, double t_max);
// A ray's tfar for t_max: infinite at or above float's largest value.
inline float ray_far(double t_max) {
  return t_max >= std::numeric_limits<float>::max() ? std::numeric_limits<float>::infinity()
                                                    : static_cast<float>(t_max);
}
// The packets brt traces coherent rays in (camera rays, a camera packet's shadow rays):
// 16 rays, one AVX-512 register a field. Measured on the Bunny row (AVX-512), rows of 16
// against rows of 8: 4-5 % more frames without sharp lights, 7-10 % with one; where Embree
// has no 16-wide kernels (AVX2) it splits each packet into two of 8.
constexpr int kPacketWidth = 16;
using RayHitPacket = RTCRayHit16;
// Lane i of a packet set to make_ray(o, d, t_max), field by field (inline: a frame fills a
// lane per camera ray).
inline void set_packet_ray(RayHitPacket& packet, int i, Vec3 o, Vec3 d, double t_max) {
  packet.ray.org_x[i] = static_cast<float>(o.x), packet.ray.org_y[i] = static_cast<float>(o.y);
  packet.ray.org_z[i] = static_cast<float>(o.z);
  packet.ray.dir_x[i] = static_cast<float>(d.x), packet.ray.dir_y[i] = static_cast<float>(d.y);
  packet.ray.dir_z[i] = static_cast<float>(d.z);
  packet.ray.tnear[i] = 0.0f, packet.ray.tfar[i] = ray_far(t_max), packet.ray.time[i] = 0.0f;
  packet.ray.mask[i] = 0xFFFFFFFFu, packet.ray.id[i] = 0, packet.ray.flags[i] = 0;
  packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace brt
