#pragma once
// Pinhole camera rays: pixel (0, 0) is the top-left corner of the image.
#include <cmath>

#include "core/math/constants.h"
#include "core/scene/scene.h"

namespace brt {

class CameraRays {
 public:
  explicit CameraRays(const Camera& c) : eye_(c.eye) {
    forward_ = normalized(c.look_at - c.eye);
    right_ = normalized(cross(forward_, c.up));
    up_ = cross(right_, forward_);
    const double tan_half = std::tan(c.fov_degrees / (2 * kDegrees));
    const double aspect = static_cast<double>(c.width) / c.height;
    // Per pixel, multiplications only (this runs for every camera sample).
    x_scale_ = 2 * tan_half * aspect / c.width;
    x_offset_ = tan_half * aspect;
    y_scale_ = 2 * tan_half / c.height;
    y_offset_ = tan_half;
  }
  Vec3 origin() const { return eye_; }
  // Direction through image position (x, y) in pixels (fractional).
  Vec3 direction(double x, double y) const {
    Vec3 d;
    directions(&x, &y, 1, &d);
    return d;
  }
  static constexpr int kMostDirections = 16;  // a camera packet (kPacketWidth)
  // direction() of n image positions at once (n <= kMostDirections): the same bits, the square roots and
  // divisions of all n in one vectorised pass instead of a latency-bound chain each.
  void directions(const double* x, const double* y, int n, Vec3* out) const {
    float length_squared[kMostDirections], inverse[kMostDirections];
    for (int i = 0; i < n; ++i) {
      out[i] = unnormalised(x[i], y[i]);
      length_squared[i] = static_cast<float>(dot(out[i], out[i]));
    }
    // Unit to float precision, what Embree traces: a float square root and division are a
    // few times faster than double ones, and this runs per camera sample.
    for (int i = 0; i < n; ++i) inverse[i] = 1.0f / std::sqrt(length_squared[i]);
    for (int i = 0; i < n; ++i) out[i] = inverse[i] * out[i];
  }

 private:
  Vec3 unnormalised(double x, double y) const {
    const double sx = x * x_scale_ - x_offset_, sy = y_offset_ - y * y_scale_;
    return forward_ + sx * right_ + sy * up_;
  }
  Vec3 eye_, forward_, right_, up_;
  double x_scale_, x_offset_, y_scale_, y_offset_;
};

// The pixels of a camera packet of `lanes` rays with its corner at (x0, y0): a block
// kPacketBlockWidth wide and lanes / kPacketBlockWidth high, clipped to x < x1 and y < y1;
// returns how many. A square block's rays diverge less than a row's (measured on the Bunny
// row at 16 lanes: 4 x 4 gives 3-5 % more frames than 16 x 1, with a sharp light too).
constexpr int kPacketBlockWidth = 4;
inline int packet_pixels(int x0, int y0, int x1, int y1, int lanes, int* x, int* y) {
  int n = 0;
  for (int dy = 0; dy < lanes / kPacketBlockWidth && y0 + dy < y1; ++dy)
    for (int dx = 0; dx < kPacketBlockWidth && x0 + dx < x1; ++dx) x[n] = x0 + dx, y[n++] = y0 + dy;
  return n;
}

}  // namespace brt
