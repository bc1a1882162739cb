#include "renderer/render/frame_parts.h"

#include <algorithm>
#include <chrono>

#include "core/trace/embree_device.h"
#include "renderer/render/camera_rays.h"

namespace brt {
namespace {

template <typename F>
double median_of_three(F work) {
  double t[3];
  for (double& seconds : t) {
    const auto start = std::chrono::steady_clock::now();
    work();
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::sort(t, t + 3);
  return t[1];
}

}  // namespace

Scene opaque_twin(Scene scene) {
  for (Material& m : scene.materials)
    if (m.kind == Material::Kind::bi_scale) m.kind = Material::Kind::surface;
  return scene;
}

void plain_camera_packets(RTCScene scene, const Camera& cam) {
  const CameraRays camera(cam);
#pragma omp parallel for schedule(dynamic, 1)
  for (int y0 = 0; y0 < cam.height; y0 += kPacketWidth / kPacketBlockWidth)
    for (int x0 = 0; x0 < cam.width; x0 += kPacketBlockWidth) {
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      int x[kPacketWidth], y[kPacketWidth];
      const int lanes = packet_pixels(x0, y0, cam.width, cam.height, kPacketWidth, x, y);
      alignas(64) RayHitPacket packet;
      alignas(64) int valid[kPacketWidth];
      for (int i = 0; i < kPacketWidth; ++i) {
        valid[i] = i < lanes ? -1 : 0;
        set_packet_ray(packet, i, camera.origin(), i < lanes ? camera.direction(x[i] + 0.5, y[i] + 0.5) : Vec3{0, 0, 1},
                       1e30);
      }
      rtcIntersect16(valid, scene, &context, &packet);
    }
}

void host_camera_packets(const RenderScene& geometry, const Camera& cam) {
  const CameraRays camera(cam);
#pragma omp parallel for schedule(dynamic, 1)
  for (int y0 = 0; y0 < cam.height; y0 += kPacketWidth / kPacketBlockWidth)
    for (int x0 = 0; x0 < cam.width; x0 += kPacketBlockWidth) {
      Vec3 d[kPacketWidth];
      bool found[kPacketWidth];
      SurfaceHit hits[kPacketWidth];
      int x[kPacketWidth], y[kPacketWidth];
      const int lanes = packet_pixels(x0, y0, cam.width, cam.height, kPacketWidth, x, y);
      for (int i = 0; i < lanes; ++i) d[i] = camera.direction(x[i] + 0.5, y[i] + 0.5);
      geometry.intersect_camera_packet(camera.origin(), d, lanes, found, hits, true);
    }
}

FrameParts time_frame_parts(const RenderScene& opaque, const RenderScene& brt, const Camera& camera) {
  FrameParts p;
  p.traversal = median_of_three([&] { plain_camera_packets(opaque.embree_scene(), camera); });
  p.records = median_of_three([&] { host_camera_packets(opaque, camera); }) - p.traversal;
  p.votf = median_of_three([&] { host_camera_packets(brt, camera); }) - p.traversal - p.records;
  return p;
}

}  // namespace brt
