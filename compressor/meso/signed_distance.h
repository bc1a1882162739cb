#pragma once
// The VOTF's 2D signed distance: for a periodic coverage mask over the tile's texels, the
// distance in texels from each texel centre to the mask's boundary, positive where
// covered. The boundary is taken half-way between a covered and an uncovered texel centre,
// so the zero crossing of the (bilinearly interpolated) distance lies on it.
#include <vector>

namespace brt {

// mask: width * height, row-major, true = covered. A mask without any uncovered texel
// (or without any covered one) gives +limit (or -limit) everywhere.
std::vector<float> periodic_signed_distance(const std::vector<bool>& mask, int width, int height, float limit);

}  // namespace brt
