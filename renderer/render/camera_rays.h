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
    tan_half_ = std::tan(c.fov_degrees / (2 * kDegrees));
    aspect_ = static_cast<double>(c.width) / c.height;
    width_ = c.width;
    height_ = c.height;
  }
  Vec3 origin() const { return eye_; }
  // Direction through image position (x, y) in pixels (fractional).
  Vec3 direction(double x, double y) const {
    const double sx = (2 * x / width_ - 1) * tan_half_ * aspect_, sy = (1 - 2 * y / height_) * tan_half_;
    return normalized(forward_ + sx * right_ + sy * up_);
  }

 private:
  Vec3 eye_, forward_, right_, up_;
  double tan_half_, aspect_;
  int width_, height_;
};

}  // namespace brt
