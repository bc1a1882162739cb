#pragma once
// The spherical Fibonacci lattice: n directions spread nearly uniformly over the sphere
// (a spiral about +Y, point i at height 1 - (2i + 1)/n, turned by the golden angle),
// deterministic. The transfer's integration directions and the lighting fit's test
// normals.
#include <vector>

#include "core/math/vec3.h"

namespace brt {

std::vector<Vec3> fibonacci_sphere(int n);

}  // namespace brt
