#pragma once
// Loading a lat-long environment map as lighting input, with the checks every consumer
// needs: the 2:1 shape, finite values, and no negative radiance.
#include <cstddef>
#include <string>

#include "core/image/image.h"

namespace brt {

struct EnvironmentMap {
  Image image;
  std::size_t negative_values_clamped = 0;  // channel values below 0, set to 0
};

// Throws brt::Error naming the file when it is unreadable, not 2:1, or holds a NaN or an
// infinity (naming the first such pixel and channel).
EnvironmentMap load_environment_map(const std::string& path);

// The checks alone, for maps made in memory; `source` names the map in messages.
void check_latlong_shape(const Image& image, const std::string& source);
std::size_t check_finite_and_clamp(Image& image, const std::string& source);

}  // namespace brt
