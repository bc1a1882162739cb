#include "compressor/sky/sky_model.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/sphere/latlong.h"
#include "core/util/error.h"

namespace brt {
namespace {

constexpr double kDegree = M_PI / 180.0;
const Rgb kSunColour{1.0, 0.92, 0.80};
const Rgb kGroundColour{0.8, 0.7, 0.6};
constexpr double kGroundLevel = 0.25;  // ground radiance, relative to the zenith luminance
const Rgb kOvercastColour{0.95, 1.0, 1.05};

// Perez et al. distribution coefficients A..E, linear in turbidity (Preetham, table 2).
struct Perez {
  double a, b, c, d, e;
  double operator()(double cos_theta, double gamma) const {
    const double cos_gamma = std::cos(gamma);
    return (1 + a * std::exp(b / std::max(cos_theta, 1e-4))) *
           (1 + c * std::exp(d * gamma) + e * cos_gamma * cos_gamma);
  }
};

Perez luminance_coefficients(double t) {
  return {0.1787 * t - 1.4630, -0.3554 * t + 0.4275, -0.0227 * t + 5.3251, 0.1206 * t - 2.5771, -0.0670 * t + 0.3703};
}
Perez x_coefficients(double t) {
  return {-0.0193 * t - 0.2592, -0.0665 * t + 0.0008, -0.0004 * t + 0.2125, -0.0641 * t - 0.8989, -0.0033 * t + 0.0452};
}
Perez y_coefficients(double t) {
  return {-0.0167 * t - 0.2608, -0.0950 * t + 0.0092, -0.0079 * t + 0.2102, -0.0441 * t - 1.6537, -0.0109 * t + 0.0529};
}

// Zenith luminance (kcd/m^2) and chromaticity for sun zenith angle theta_s (Preetham, A.2).
struct Zenith {
  double luminance, x, y;
};

Zenith zenith_values(double t, double theta_s) {
  const double chi = (4.0 / 9.0 - t / 120.0) * (M_PI - 2 * theta_s);
  const double luminance = (4.0453 * t - 4.9710) * std::tan(chi) - 0.2155 * t + 2.4192;
  const double s1 = theta_s, s2 = s1 * s1, s3 = s2 * s1, t2 = t * t;
  const double x = t2 * (0.00166 * s3 - 0.00375 * s2 + 0.00209 * s1) +
                   t * (-0.02903 * s3 + 0.06377 * s2 - 0.03202 * s1 + 0.00394) +
                   (0.11693 * s3 - 0.21196 * s2 + 0.06052 * s1 + 0.25886);
  const double y = t2 * (0.00275 * s3 - 0.00610 * s2 + 0.00317 * s1) +
                   t * (-0.04214 * s3 + 0.08970 * s2 - 0.04153 * s1 + 0.00516) +
                   (0.15346 * s3 - 0.26756 * s2 + 0.06670 * s1 + 0.26688);
  return {luminance, x, y};
}

Rgb xyY_to_rgb(double x, double y, double luminance) {
  const double X = x / y * luminance, Z = (1 - x - y) / y * luminance, Y = luminance;
  return {std::max(0.0, 3.2406 * X - 1.5372 * Y - 0.4986 * Z), std::max(0.0, -0.9689 * X + 1.8758 * Y + 0.0415 * Z),
          std::max(0.0, 0.0557 * X - 0.2040 * Y + 1.0570 * Z)};
}

class SkyModel {
 public:
  explicit SkyModel(const SkyOptions& o)
      : overcast_(o.overcast),
        overcast_zenith_(o.overcast_zenith),
        sun_(sun_direction(o)),
        theta_s_((90.0 - o.sun_elevation_deg) * kDegree),
        fy_(luminance_coefficients(o.turbidity)),
        fx_(x_coefficients(o.turbidity)),
        fyc_(y_coefficients(o.turbidity)),
        zenith_(zenith_values(o.turbidity, theta_s_)) {}

  Rgb radiance(Vec3 w) const {
    if (overcast_) {
      if (w.y <= 0) return (kGroundLevel * overcast_zenith_) * kGroundColour;
      return (overcast_zenith_ * (1 + 2 * w.y) / 3) * kOvercastColour;
    }
    if (w.y <= 0) return (kGroundLevel * zenith_.luminance) * kGroundColour;
    const double gamma = angle_between(w, sun_);
    const double luminance = zenith_.luminance * fy_(w.y, gamma) / fy_(1.0, theta_s_);
    const double x = zenith_.x * fx_(w.y, gamma) / fx_(1.0, theta_s_);
    const double y = zenith_.y * fyc_(w.y, gamma) / fyc_(1.0, theta_s_);
    return xyY_to_rgb(x, y, luminance);
  }

 private:
  bool overcast_;
  double overcast_zenith_;
  Vec3 sun_;
  double theta_s_;
  Perez fy_, fx_, fyc_;
  Zenith zenith_;
};

// Fraction of pixel (x, y) covered by the sun disc, by stratified sub-samples weighted by
// their solid angle, at least 8 across the disc's radius so that even a disc much smaller
// than a pixel keeps its energy to about a percent.
double sun_coverage(const LatLongGrid& grid, int x, int y, Vec3 sun, double radius) {
  const double pixel = M_PI / grid.height;
  const int kSub = std::clamp(static_cast<int>(std::ceil(8 * pixel / radius)), 16, 512);
  double covered = 0, total = 0;
  for (int j = 0; j < kSub; ++j) {
    const double theta = M_PI * (y + (j + 0.5) / kSub) / grid.height;
    for (int i = 0; i < kSub; ++i) {
      const double phi = 2 * M_PI * (x + (i + 0.5) / kSub) / grid.width;
      const double weight = std::sin(theta);
      total += weight;
      if (angle_between(spherical_direction(theta, phi), sun) <= radius) covered += weight;
    }
  }
  return total > 0 ? covered / total : 0;
}

}  // namespace

void check_sky_options(const SkyOptions& o) {
  if (!(o.sun_elevation_deg >= 0 && o.sun_elevation_deg <= 90))
    throw Error(fmt::format("--sun-elevation {}: expected 0..90 degrees", o.sun_elevation_deg));
  if (!std::isfinite(o.sun_azimuth_deg)) throw Error("--sun-azimuth: expected a finite angle in degrees");
  if (!(o.turbidity >= 1.7 && o.turbidity <= 10))
    throw Error(fmt::format("--turbidity {}: expected 1.7..10", o.turbidity));
  if (!(o.sun_radius_deg > 0 && o.sun_radius_deg <= 10))
    throw Error(fmt::format("--sun-radius {}: expected (0, 10] degrees", o.sun_radius_deg));
  if (!(o.sun_radiance >= 0 && std::isfinite(o.sun_radiance)))
    throw Error(fmt::format("sun radiance {}: expected a finite value >= 0", o.sun_radiance));
  if (!(o.overcast_zenith > 0 && o.overcast_zenith <= 1e3))
    throw Error(fmt::format("--zenith {}: expected (0, 1000] kcd/m^2", o.overcast_zenith));
  for (std::size_t i = 0; i < o.lamps.size(); ++i) {
    const SkyOptions::Lamp& l = o.lamps[i];
    if (!(l.elevation_deg >= -90 && l.elevation_deg <= 90) || !std::isfinite(l.azimuth_deg) ||
        !(l.radius_deg > 0 && l.radius_deg <= 10) || !(l.radiance >= 0 && l.radiance <= 1e6))
      throw Error(fmt::format("--lamp {} {} {} {} (lamp {}): expected elevation -90..90, a finite azimuth, radius "
                              "(0, 10] degrees and radiance 0..1e6",
                              l.elevation_deg, l.azimuth_deg, l.radius_deg, l.radiance, i + 1));
  }
  if (o.height < 2 || o.width != 2 * o.height || o.height > 16384)
    throw Error(fmt::format("--size {} {}: expected W = 2 x H with 2 <= H <= 16384", o.width, o.height));
}

Vec3 sun_direction(const SkyOptions& o) {
  return spherical_direction((90.0 - o.sun_elevation_deg) * kDegree, o.sun_azimuth_deg * kDegree);
}

Image make_sky(const SkyOptions& options) {
  check_sky_options(options);
  const SkyModel sky(options);
  const LatLongGrid grid{options.width, options.height};
  struct Disc {
    Vec3 centre;
    double radius;
    Rgb radiance;
  };
  std::vector<Disc> discs;
  if (!options.overcast)
    discs.push_back({sun_direction(options), options.sun_radius_deg * kDegree, options.sun_radiance * kSunColour});
  for (const SkyOptions::Lamp& l : options.lamps)
    discs.push_back({spherical_direction((90.0 - l.elevation_deg) * kDegree, l.azimuth_deg * kDegree),
                     l.radius_deg * kDegree, l.radiance * kSunColour});
  // A pixel spans at most pi / H by (2 pi / W) sin(theta) = pi / H radians, so one whose
  // centre is farther than radius + sqrt(2) pi / H from a disc's centre cannot touch it.
  const double pixel_diagonal = 1.5 * M_PI / options.height;
  Image image(options.width, options.height);
#pragma omp parallel for schedule(static)
  for (int y = 0; y < options.height; ++y)
    for (int x = 0; x < options.width; ++x) {
      const Vec3 w = grid.direction(x, y);
      Rgb value = sky.radiance(w);
      for (const Disc& d : discs)
        if (angle_between(w, d.centre) <= d.radius + pixel_diagonal) {
          const double coverage = sun_coverage(grid, x, y, d.centre, d.radius);
          value = (1 - coverage) * value + coverage * d.radiance;
        }
      image.set(x, y, value);
    }
  return image;
}

}  // namespace brt
