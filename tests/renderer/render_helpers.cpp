#include "tests/renderer/render_helpers.h"

#include "renderer/bi_scale/ground_truth.h"
#include "renderer/render/animation.h"

namespace brt::test {

RenderResult render_text(const std::string& json, const std::string& dir, const RenderSettings& s) {
  Scene scene = parse_scene(json, "test.json", dir);
  expand_ground_truth(scene);  // as brt-render's default --mode does
  const RenderScene geometry(scene, s.plugin_path);
  const EnvironmentLight environment(scene.environment, s.env_importance);
  const LightSet lights(scene, environment);
  const PathContext context{geometry, lights, environment, scene.integrator};
  geometry.begin_frame(frame_at(0, environment.rotation_degrees()));  // as brt-render does before every frame
  return render_image(context, scene.camera, {s.spp, 0, s.seed});
}

}  // namespace brt::test
