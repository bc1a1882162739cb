#include "core/sphere/latlong.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace brt {

Vec3 spherical_direction(double theta, double phi) {
  const double s = std::sin(theta);
  return {s * std::cos(phi), std::cos(theta), s * std::sin(phi)};
}

double LatLongGrid::theta(int y) const { return M_PI * (y + 0.5) / height; }
double LatLongGrid::phi(int x) const { return 2.0 * M_PI * (x + 0.5) / width; }
Vec3 LatLongGrid::direction(int x, int y) const { return spherical_direction(theta(y), phi(x)); }

double LatLongGrid::solid_angle(int y) const {
  const double top = M_PI * y / height, bottom = M_PI * (y + 1) / height;
  // cos a - cos b = 2 sin((a + b) / 2) sin((b - a) / 2): no cancellation near the poles.
  return (2.0 * M_PI / width) * 2.0 * std::sin(0.5 * (top + bottom)) * std::sin(0.5 * (bottom - top));
}

void LatLongGrid::pixel_of(Vec3 w, int& x, int& y) const {
  const double theta_w = std::acos(std::clamp(w.y, -1.0, 1.0));
  double phi_w = std::atan2(w.z, w.x);
  if (phi_w < 0) phi_w += 2.0 * M_PI;
  x = std::clamp(static_cast<int>(phi_w / (2.0 * M_PI) * width), 0, width - 1);
  y = std::clamp(static_cast<int>(theta_w / M_PI * height), 0, height - 1);
}

std::vector<Vec3> LatLongGrid::directions() const {
  std::vector<Vec3> out;
  out.reserve(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) out.push_back(direction(x, y));
  return out;
}

double latlong_squared_distance(const Image& a, const Image& b) {
  const LatLongGrid grid{a.width, a.height};
  double total = 0;
  for (int y = 0; y < a.height; ++y) {
    double row = 0;
    for (int x = 0; x < a.width; ++x) row += sum_of_squares(a.at(x, y) - b.at(x, y));
    total += grid.solid_angle(y) * row;
  }
  return total;
}

double latlong_squared_norm(const Image& a) { return latlong_squared_distance(a, Image(a.width, a.height)); }

double latlong_relative_l2_error(const Image& reference, const Image& approximation) {
  const double norm = latlong_squared_norm(reference);
  const double distance = latlong_squared_distance(reference, approximation);
  if (norm == 0) return distance == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return std::sqrt(distance / norm);
}

}  // namespace brt
