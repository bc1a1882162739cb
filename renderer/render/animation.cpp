#include "renderer/render/animation.h"

#include "core/math/constants.h"
#include "core/math/rotation.h"

namespace brt {

Camera orbited(const Camera& camera, double degrees) {
  Camera c = camera;
  const Rotation turn = Rotation::axis_angle(camera.up, degrees * kPi / 180);
  c.eye = camera.look_at + turn.apply(camera.eye - camera.look_at);
  return c;
}

brt_frame frame_at(int index, double environment_degrees) {
  brt_frame f{};
  f.index = static_cast<std::uint32_t>(index);
  Rotation::about_y_degrees(environment_degrees).to_floats(f.environment_rotation);
  return f;
}

}  // namespace brt
