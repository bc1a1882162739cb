#pragma once
// Pinhole camera rays: pixel (0, 0) is the top-left corner of the image.
#include <cmath>

#include "core/math/constants.h"
#include "renderer/scene/scene.h"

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
    const double sx = x * x_scale_ - x_offset_, sy = y_offset_ - y * y_scale_;
    const Vec3 d = forward_ + sx * right_ + sy * up_;
    // Unit to float precision, what Embree traces: a float square root and division are a
    // few times faster than double ones, and this runs per camera sample.
    const float inverse = 1.0f / std::sqrt(static_cast<float>(dot(d, d)));
    return inverse * d;
  }

 private:
  Vec3 eye_, forward_, right_, up_;
  double x_scale_, x_offset_, y_scale_, y_offset_;
};

}  // namespace brt
