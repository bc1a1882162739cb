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
  const Rotation r = Rotation::axis_angle({0, 1, 0}, environment_degrees * kPi / 180);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) f.environment_rotation[3 * i + j] = static_cast<float>(r.m[i][j]);
  return f;
}

}  // namespace brt
