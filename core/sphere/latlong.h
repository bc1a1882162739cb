#pragma once
// The lat-long (equirectangular) parameterisation used for every environment map.
// Convention: +Y is up. Row y covers polar angles theta in [pi y / H, pi (y + 1) / H]
// measured from +Y, so row 0 is the zenith; column x covers azimuths phi in
// [2 pi x / W, 2 pi (x + 1) / W]. The direction of (theta, phi) is
// (sin theta cos phi, cos theta, sin theta sin phi).
#include <vector>

#include "core/image/image.h"
#include "core/math/vec3.h"

namespace brt {

struct LatLongGrid {
  int width = 0;
  int height = 0;

  double theta(int y) const;  // pixel centre
  double phi(int x) const;
  Vec3 direction(int x, int y) const;
  // Exact solid angle of a pixel of row y: (2 pi / W)(cos theta_top - cos theta_bottom).
  double solid_angle(int y) const;
  // The pixel whose area contains w.
  void pixel_of(Vec3 w, int& x, int& y) const;
  // Pixel-centre directions of every pixel, row-major.
  std::vector<Vec3> directions() const;
};

Vec3 spherical_direction(double theta, double phi);

// LatLongGrid::pixel_of for lookups on the render path (every ray that leaves the scene
// asks), without acos and atan2: the row and column are decided by comparing the direction
// with their tabulated edges (cos theta; sin(phi - phi_edge) >= 0), walking from a start.
// The start is this thread's previous answer when the direction lies within a pixel of
// it (neighbouring camera rays see the same texel or the next), else a polynomial guess of
// both angles (within 1e-5 rad). The answer does not depend on the start; it is
// pixel_of's except for directions within rounding of an edge, which may take the pixel
// on the edge's other side (tests/core/latlong_test.cpp).
class LatLongLocator {
 public:
  LatLongLocator() = default;  // for holders without a map: pixel_of needs a grid
  explicit LatLongLocator(LatLongGrid grid);
  void pixel_of(Vec3 w, int& x, int& y) const;  // w a unit vector
  // cos theta at the top of row y (y = height: the bottom of the last row).
  double row_top_cos(int y) const { return row_cos_[y]; }

 private:
  void guess(double wx, double wy, double wz, int& x, int& y) const;
  LatLongGrid grid_;
  std::vector<double> row_cos_;            // cos theta at each row's top, and at the last row's bottom
  std::vector<double> col_cos_, col_sin_;  // of phi at each column's left edge, and the last's right
};

// sum over pixels of solid angle * |a - b|^2 (RGB): the squared L2 distance over the sphere.
double latlong_squared_distance(const Image& a, const Image& b);
// sum over pixels of solid angle * |a|^2.
double latlong_squared_norm(const Image& a);
// |reference - approximation| / |reference| in L2 over the sphere; 0 when both are black.
double latlong_relative_l2_error(const Image& reference, const Image& approximation);

}  // namespace brt
