#include "core/image/environment_map.h"

#include <cmath>

#include <fmt/format.h>

#include "core/image/image_io.h"
#include "core/util/error.h"

namespace brt {

void check_latlong_shape(const Image& image, const std::string& source) {
  if (image.width != 2 * image.height || image.height < 2)
    throw Error(fmt::format("{}: not a lat-long map: {} x {} pixels, expected width = 2 x height and at least 2 rows",
                            source, image.width, image.height));
}

std::size_t check_finite_and_clamp(Image& image, const std::string& source) {
  check_finite_image(image, source);
  std::size_t clamped = 0;
  for (float& v : image.rgb) {
    if (v < 0) {
      v = 0;
      ++clamped;
    }
  }
  return clamped;
}

EnvironmentMap load_environment_map(const std::string& path) {
  EnvironmentMap map{read_image(path), 0};
  check_latlong_shape(map.image, path);
  map.negative_values_clamped = check_finite_and_clamp(map.image, path);
  return map;
}

}  // namespace brt
