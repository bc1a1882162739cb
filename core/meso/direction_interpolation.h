#pragma once
// Interpolating tabulated directions (a material's light or view directions) at any
// direction (docs/design.md, "Directions between samples"): the directions are
// triangulated on the sphere (the convex hull of the unit vectors, with Qhull: a spherical
// Delaunay triangulation) and a direction takes the barycentric weights of the three
// enclosing directions. A set above the horizon is closed by the south pole: beyond its
// outermost ring, and below the horizon, the triangles that reach the pole give their two
// ring directions renormalised weights, so values are clamped at the outermost ring. A set
// reaching below the horizon (lights on both sides, bonn162) is triangulated as it is.
// Sets of one or two directions take the nearest.
// A lookup starts at the triangle a coarse octahedral grid stores for the
// direction's cell and walks across the edge with the most negative weight until all
// three are non-negative (a visibility walk, which ends on a Delaunay triangulation): a
// few steps instead of a search over all triangles (this runs per shaded hit).
#include <array>
#include <cstdint>
#include <vector>

#include "core/math/vec3.h"

namespace brt {

struct DirectionWeights {
  std::array<std::uint32_t, 3> index{};  // into the direction set
  std::array<double, 3> weight{};        // non-negative, summing to 1 (unused slots 0)
};

class DirectionInterpolator {
 public:
  // `directions`: unit vectors in the tile frame (+Y the normal) surrounding the normal
  // (all above the horizon, or surrounding the origin). Throws brt::Error for repeated
  // directions or when Qhull cannot triangulate them.
  explicit DirectionInterpolator(const std::vector<Vec3>& directions);

  DirectionWeights weights(Vec3 direction) const;
  std::size_t triangle_count() const { return triangles_.size(); }

 private:
  struct Triangle {
    std::array<std::uint32_t, 3> vertex;     // kPole for the added south pole
    Vec3 inverse_rows[3];                    // rows of the inverse of [v0 v1 v2]: weights = M^-1 d
    std::array<std::uint32_t, 3> neighbour;  // across the edge opposite vertex k (kNone: none)
  };
  static constexpr std::uint32_t kPole = 0xFFFFFFFFu, kNone = 0xFFFFFFFFu;
  static constexpr int kGridSide = 32;
  void link_neighbours();
  std::uint32_t locate(Vec3 direction, double barycentrics[3]) const;
  std::uint32_t search(Vec3 direction) const;
  static std::size_t cell(Vec3 direction);
  std::vector<Vec3> directions_;
  std::vector<Triangle> triangles_;
  std::vector<std::uint32_t> start_;  // per grid cell: the triangle holding its centre
};

}  // namespace brt
