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

namespace {

// atan2(b, a) in [-pi, pi] to within 1e-5 rad: a minimax polynomial of the octant's
// tangent, no library call.
double approximate_atan2(double b, double a) {
  const double ab = std::fabs(a), bb = std::fabs(b), hi = std::max(ab, bb);
  if (!(hi > 0)) return 0;
  const double t = std::min(ab, bb) / hi, s = t * t;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * t + t;
  if (bb > ab) r = M_PI / 2 - r;
  if (a < 0) r = M_PI - r;
  return b < 0 ? -r : r;
}

// The cell of a fraction of the range (NaN to 0), clamped to [0, cells).
int cell_of(double fraction, int cells) {
  const double c = fraction * cells;
  return c >= 0 ? std::min(cells - 1, static_cast<int>(c)) : 0;
}

// This thread's last answer, the next lookup's start (any start gives the same answer).
thread_local int last_x = 0, last_y = 0;

}  // namespace

LatLongLocator::LatLongLocator(LatLongGrid grid) : grid_(grid) {
  for (int y = 0; y <= grid.height; ++y) row_cos_.push_back(std::cos(M_PI * y / grid.height));
  for (int x = 0; x <= grid.width; ++x) {
    col_cos_.push_back(x == grid.width ? 1.0 : std::cos(2.0 * M_PI * x / grid.width));
    col_sin_.push_back(x == grid.width ? 0.0 : std::sin(2.0 * M_PI * x / grid.width));
  }
}

void LatLongLocator::guess(double wx, double wy, double wz, int& x, int& y) const {
  y = cell_of(approximate_atan2(std::sqrt(wx * wx + wz * wz), wy) / M_PI, grid_.height);
  double phi = approximate_atan2(wz, wx);
  if (phi < 0) phi += 2.0 * M_PI;
  x = cell_of(phi / (2.0 * M_PI), grid_.width);
}

void LatLongLocator::pixel_of(Vec3 w, int& x, int& y) const {
  const int W = grid_.width, H = grid_.height;
  const double wx = w.x, wy = w.y, wz = w.z;  // once, in registers (not a Vec3 copied per helper call)
  // Row r holds cos theta in (row_cos_[r + 1], row_cos_[r]]; column c holds phi in
  // [phi_c, phi_{c+1}), and sin(phi - phi_c) >= 0 says phi is at or past edge c on the
  // half circle after it.
  auto below_top = [&](int r) { return wy <= row_cos_[r]; };
  auto at_or_past = [&](int c) { return wz * col_cos_[c] - wx * col_sin_[c] >= 0; };
  x = std::min(last_x, W - 1), y = std::min(last_y, H - 1);
  const bool near_row = below_top(std::max(0, y - 1)) && !below_top(std::min(H, y + 2));  // rows y -+ 1
  const bool near_column = W > 3 && at_or_past(x == 0 ? W - 1 : x - 1) &&
                           !at_or_past(x + 2 > W ? x + 2 - W : x + 2);  // columns x -+ 1, cyclic
  if (!near_row || !near_column) guess(wx, wy, wz, x, y);
  while (y > 0 && !below_top(y)) --y;
  while (y + 1 < H && below_top(y + 1)) ++y;
  if (wx == 0 && wz == 0) {
    x = 0;  // the poles: pixel_of's atan2(0, 0) = 0
  } else {  // each step the shorter way round; at most W steps (a non-finite w stops there)
    for (int step = 0; step < W && !at_or_past(x); ++step) x = x == 0 ? W - 1 : x - 1;
    for (int step = 0; step < W && at_or_past(x + 1); ++step) x = x + 1 == W ? 0 : x + 1;
  }
  last_x = x, last_y = y;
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
