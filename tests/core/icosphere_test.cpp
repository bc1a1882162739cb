// Uniform direction sets: sizes, unit length, and how evenly they cover the sphere.
#include "core/sphere/icosphere.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/srbf/gaussian.h"

namespace brt {
namespace {

std::vector<double> nearest_neighbour_angles(const std::vector<Vec3>& points) {
  std::vector<double> nearest(points.size(), M_PI);
  for (std::size_t i = 0; i < points.size(); ++i)
    for (std::size_t j = 0; j < points.size(); ++j)
      if (i != j) nearest[i] = std::min(nearest[i], angle_between(points[i], points[j]));
  return nearest;
}

TEST(Icosphere, SizesMatchTheSubdivisionLevels) {
  const int expected[] = {12, 42, 162, 642, 2562, 10242};
  for (int level = 0; level <= kMaxIcosphereLevel; ++level) {
    EXPECT_EQ(icosphere_size(level), expected[level]);
    EXPECT_EQ(static_cast<int>(icosphere_directions(level).size()), expected[level]);
    EXPECT_EQ(icosphere_level_for_size(expected[level]), level);
  }
  EXPECT_EQ(icosphere_level_for_size(100), -1);
}

TEST(Icosphere, DirectionsAreUnitAndEvenlySpaced) {
  for (int level = 0; level <= 4; ++level) {
    const std::vector<Vec3> points = icosphere_directions(level);
    for (const Vec3& p : points) EXPECT_NEAR(length(p), 1.0, 1e-15);
    const std::vector<double> nearest = nearest_neighbour_angles(points);
    const auto [lo, hi] = std::minmax_element(nearest.begin(), nearest.end());
    EXPECT_GT(*lo, 0.0);
    // Midpoint subdivision projected onto the sphere stretches the faces near the original
    // vertices; the spread stays below this bound at every level.
    EXPECT_LT(*hi / *lo, 1.25) << "level " << level;
    const double mean = std::accumulate(nearest.begin(), nearest.end(), 0.0) / nearest.size();
    EXPECT_NEAR(icosphere_spacing(level), mean, 0.08 * mean) << "level " << level;
  }
}

TEST(Icosphere, BandwidthGivesTheChosenOverlapAtTheNeighbourSpacing) {
  for (int level = 0; level <= kMaxIcosphereLevel; ++level) {
    const Vec3 a{0, 1, 0};
    const double spacing = icosphere_spacing(level);
    const Vec3 b{std::sin(spacing), std::cos(spacing), 0};
    EXPECT_NEAR(gaussian_srbf(b, a, icosphere_bandwidth(level)), kNeighbourOverlap, 1e-12);
  }
}

}  // namespace
}  // namespace brt
