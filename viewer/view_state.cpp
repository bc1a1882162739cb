#include "viewer/view_state.h"

#include <algorithm>
#include <cmath>

#include "core/math/constants.h"
#include "core/math/rotation.h"

namespace brt {

bool ViewState::same_image(const ViewState& o) const {
  const auto same = [](Vec3 a, Vec3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; };
  return same(camera.eye, o.camera.eye) && same(camera.look_at, o.camera.look_at) && turn_degrees == o.turn_degrees &&
         mode == o.mode && votf == o.votf && visibility_aa == o.visibility_aa;
}

void orbit(Camera& camera, double yaw, double pitch) {
  const Vec3 up = normalized(camera.up);
  Vec3 offset = Rotation::axis_angle(up, yaw * kPi / 180).apply(camera.eye - camera.look_at);
  // The angle between the offset and up, kept within [1, 179] degrees.
  const double r = length(offset), from_up = std::acos(std::clamp(dot(offset, up) / r, -1.0, 1.0)) * 180 / kPi;
  // Turning about the right axis by +a takes the eye a degrees further from up.
  const double turned = std::clamp(from_up - pitch, 1.0, 179.0) - from_up;
  const Vec3 right = normalized(cross(up, offset));
  offset = Rotation::axis_angle(right, turned * kPi / 180).apply(offset);
  camera.eye = camera.look_at + offset;
}

void pan(Camera& camera, double dx, double dy) {
  const Vec3 back = camera.eye - camera.look_at;
  const Vec3 right = normalized(cross(camera.up, back)), up = normalized(cross(back, right));
  const double height = 2 * length(back) * std::tan(camera.fov_degrees * kPi / 360);
  const Vec3 move = height * (dx * right + dy * up);
  camera.eye = camera.eye + move;
  camera.look_at = camera.look_at + move;
}

void dolly(Camera& camera, double factor) {
  camera.eye = camera.look_at + std::max(factor, 1e-6) * (camera.eye - camera.look_at);
}

}  // namespace brt
