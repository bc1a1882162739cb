#include "renderer/render/pixel_ids.h"

#include <nlohmann/json.hpp>

#include <limits>

#include "core/image/image_io.h"
#include "renderer/compare/reference_errors.h"
#include "renderer/render/camera_rays.h"

namespace brt {

PixelIds pixel_ids(const RenderScene& geometry, const Camera& camera) {
  const CameraRays rays(camera);
  const std::size_t pixels = std::size_t(camera.width) * camera.height;
  PixelIds out{std::vector<float>(pixels, -1.0f), std::vector<float>(pixels, 0.0f)};
#pragma omp parallel for schedule(dynamic, 8)
  for (int y = 0; y < camera.height; ++y) {
    SurfaceHit hit;
    for (int x = 0; x < camera.width; ++x) {
      const std::size_t p = std::size_t(y) * camera.width + x;
      if (!geometry.intersect(rays.origin(), rays.direction(x + 0.5, y + 0.5), std::numeric_limits<double>::infinity(),
                              BRT_RAY_CAMERA, hit))
        continue;
      out.object[p] = static_cast<float>(hit.object);
      out.depth[p] = static_cast<float>(hit.distance);
    }
  }
  return out;
}

void write_image_with_ids(const Image& image, const RenderScene& geometry, const Scene& scene, const Camera& camera,
                          const std::string& path) {
  PixelIds ids = pixel_ids(geometry, camera);
  nlohmann::json names = nlohmann::json::array();
  for (const SceneObject& object : scene.objects) names.push_back(object.name);
  write_image(image, path, {{kObjectIdChannel, std::move(ids.object)}, {kDepthChannel, std::move(ids.depth)}},
              {{kObjectsAttribute, names.dump()}});
}

}  // namespace brt
