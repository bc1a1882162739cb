#pragma once
// Uniform direction sets: the vertices of an icosahedron subdivided `level` times
// (12, 42, 162, 642, 2562, 10242 directions for levels 0..5), and the bandwidth that
// makes Gaussian SRBF lobes at those centres overlap evenly.
#include <vector>

#include "core/math/vec3.h"

namespace brt {

constexpr int kMaxIcosphereLevel = 5;

// 10 * 4^level + 2.
int icosphere_size(int level);

// The level whose set has exactly `count` directions, or -1.
int icosphere_level_for_size(int count);

// Unit directions, deterministic order (the 12 icosahedron vertices first).
std::vector<Vec3> icosphere_directions(int level);

// Typical angle between neighbouring directions: the spacing of a hexagonal lattice with
// the same number of points, sqrt(8 pi / (sqrt(3) N)).
double icosphere_spacing(int level);

// The bandwidth at which a lobe has fallen to kNeighbourOverlap at its neighbours' centres.
constexpr double kNeighbourOverlap = 0.5;
double icosphere_bandwidth(int level);

}  // namespace brt
