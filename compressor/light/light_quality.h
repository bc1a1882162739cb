#pragma once
// How well a fit of a lat-long environment map keeps what images need from it. Images
// integrate light against transfer functions, so besides the L2 distance a fit is judged by
// its total energy and by the light convolved with two kernels: a clamped cosine
// (irradiance) and a Gaussian lobe of bandwidth 100 (a glossy reflection), each evaluated
// at 512 normals spread evenly over the sphere (a Fibonacci set). The map's convolutions
// come from pixel quadrature, the lobes' analytically (product integrals and the clamped
// cosine integral of gaussian.h), spherical harmonics' by their zonal coefficients.
#include <vector>

#include "core/image/image.h"
#include "core/sh/spherical_harmonics.h"
#include "core/srbf/lobe_set.h"

namespace brt {

constexpr double kGlossyBandwidth = 100;

struct LightingQuality {
  double l2 = 0;                // |map - fit| / |map| over the sphere, the fit averaged over each pixel
  double energy_ratio = 0;      // luminance of the fit's integral over the map's
  double irradiance_error = 0;  // relative L2 over the normals
  double glossy_error = 0;
};

// The map's side of every comparison, computed once. The L2 distance compares each pixel
// with the fit's average over that pixel (render_latlong_average): the map as the pixels
// it is, the fit as seen at the map's resolution, so a lobe that reproduces a sun of one
// pixel counts as exact.
class LightingReference {
 public:
  explicit LightingReference(const Image& map);  // keeps a reference to `map`

  LightingQuality of_lobes(const LobeSet& lobes) const;
  LightingQuality of_sh(const ShCoefficients& sh) const;

  const std::vector<Vec3>& normals() const { return normals_; }

 private:
  LightingQuality compare(const Image& fit, Rgb energy, const std::vector<Rgb>& irradiance,
                          const std::vector<Rgb>& glossy) const;

  const Image& map_;
  Rgb energy_;
  std::vector<Vec3> normals_;
  std::vector<Rgb> irradiance_, glossy_;
};

}  // namespace brt
