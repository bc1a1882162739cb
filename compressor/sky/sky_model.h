#pragma once
// The procedural daylight environment used as the default lighting: a Preetham et al.
// (1999) clear sky for a given turbidity and sun position, a sun disc whose radiance
// peaks at 1e5, and a uniform ground below the horizon. Values are linear Rec. 709 RGB in
// kcd/m^2 (the sky's zenith is typically 2..10), on the lat-long grid of latlong.h.
// Overcast: the CIE standard overcast sky instead (no sun), L(theta) = L_z (1 + 2 cos theta)/3.
// Lamps: further small discs (elevation, azimuth, radius, radiance), drawn as the sun is.
#include "core/image/image.h"
#include <vector>

#include "core/math/vec3.h"

namespace brt {

struct SkyOptions {
  double sun_elevation_deg = 30;  // above the horizon, 0..90
  double sun_azimuth_deg = 90;    // phi of latlong.h, in degrees
  double turbidity = 3;           // 1.7 (very clear) .. 10 (hazy)
  double sun_radius_deg = 0.27;   // the real sun's angular radius
  double sun_radiance = 1e5;      // peak channel of the disc
  bool overcast = false;          // CIE overcast sky of zenith luminance overcast_zenith, no sun
  double overcast_zenith = 4;
  struct Lamp {
    double elevation_deg, azimuth_deg, radius_deg, radiance;
  };
  std::vector<Lamp> lamps;
  int width = 1024, height = 512;
};

// Throws brt::Error naming the option for values outside the ranges above or a size that
// is not 2:1.
void check_sky_options(const SkyOptions& options);

Vec3 sun_direction(const SkyOptions& options);

Image make_sky(const SkyOptions& options);

}  // namespace brt
