#include "core/trace/embree_device.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/util/error.h"

namespace brt {

EmbreeDevice::EmbreeDevice() : device_(rtcNewDevice(nullptr)) {
  if (!device_)
    throw Error("cannot create an Embree device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
  rtcSetDeviceErrorFunction(device_, &EmbreeDevice::on_error, this);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

void EmbreeDevice::on_error(void* user, RTCError code, const char* message) {
  auto* self = static_cast<EmbreeDevice*>(user);
  std::lock_guard<std::mutex> lock(self->mutex_);
  if (self->error_.empty()) self->error_ = "Embree error " + std::to_string(code) + ": " + (message ? message : "");
}

void EmbreeDevice::check(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) return;
  const std::string message = what + ": " + error_;
  error_.clear();
  throw Error(message);
}

EmbreeScene::EmbreeScene(EmbreeDevice& device) : device_(device), scene_(rtcNewScene(device.get())) {
  // Robust traversal: meso-structure tiles meet edge to edge and must not leak rays.
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
}

EmbreeScene::~EmbreeScene() { rtcReleaseScene(scene_); }

unsigned EmbreeScene::add_triangles(const TriangleMesh& mesh, void* user_data) {
  RTCGeometry geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                               3 * sizeof(float), mesh.vertex_count()));
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                 3 * sizeof(unsigned), mesh.triangle_count()));
  device_.check("allocating mesh buffers");
  std::copy(mesh.positions.begin(), mesh.positions.end(), vertices);
  std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
  rtcSetGeometryUserData(geometry, user_data);
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  device_.check("adding a triangle mesh");
  return id;
}

RTCRayHit make_ray(Vec3 o, Vec3 d, double t_max) {
  RTCRayHit r{};
  r.ray.org_x = static_cast<float>(o.x);
  r.ray.org_y = static_cast<float>(o.y);
  r.ray.org_z = static_cast<float>(o.z);
  r.ray.dir_x = static_cast<float>(d.x);
  r.ray.dir_y = static_cast<float>(d.y);
  r.ray.dir_z = static_cast<float>(d.z);
  r.ray.tnear = 0.0f;
  r.ray.tfar = ray_far(t_max);
  r.ray.mask = 0xFFFFFFFFu;
  r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return r;
}

double EmbreeScene::scale() const {
  RTCBounds b;
  rtcGetSceneBounds(scene_, &b);
  double s = 0;
  for (const float v : {b.lower_x, b.lower_y, b.lower_z, b.upper_x, b.upper_y, b.upper_z})
    if (std::isfinite(v)) s = std::max(s, static_cast<double>(std::fabs(v)));
  return s > 0 ? s : 1.0;
}

void EmbreeScene::commit(const std::string& what) {
  rtcCommitScene(scene_);
  device_.check(what);
}

}  // namespace brt
