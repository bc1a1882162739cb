#include "core/sphere/fibonacci.h"

#include <algorithm>
#include <cmath>

#include "core/math/constants.h"

namespace brt {

std::vector<Vec3> fibonacci_sphere(int n) {
  std::vector<Vec3> out;
  const double golden_angle = kPi * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double y = 1 - (2 * i + 1.0) / n, r = std::sqrt(std::max(0.0, 1 - y * y)), phi = golden_angle * i;
    out.push_back({r * std::cos(phi), y, r * std::sin(phi)});
  }
  return out;
}

}  // namespace brt
