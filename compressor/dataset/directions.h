#pragma once
// Direction sets of BTF datasets, in the tile frame: +Y is the surface normal, the tile
// spans x and z. A direction's polar angle theta is measured from +Y and its azimuth phi
// from +X towards +Z, so (theta, phi) is (sin t cos p, cos t, sin t sin p), as for lat-long
// maps. File names carry whole degrees: tvTTT_pvPPP for a view, tlTTT_plPPP for a light.
#include <string>
#include <vector>

#include "core/math/vec3.h"

namespace brt {

struct Direction {
  double theta_degrees = 0, phi_degrees = 0;
  Vec3 vector;
};

Direction direction_from_degrees(double theta, double phi);

// "bonn81": rings at theta 0, 15, 30, 45, 60, 75 degrees with 1, 6, 12, 18, 20, 24 evenly
// spaced azimuths starting at 0. "icosa:N": the vertices of the level-N subdivided
// icosahedron above the horizon (theta < 89 degrees). "bonn162": bonn81 and its mirror
// image below the surface (theta 180 - t), for open structures, which are seen and lit
// from both sides; "icosa-both:N" likewise icosa:N and its mirror image. Any of them
// followed by "+horizon" adds rings at 80 and 88 degrees (12 azimuths each, the second
// starting at 15) before the mirror image, so grazing directions are sampled, not
// continued. Throws brt::Error naming `option`.
std::vector<Direction> direction_set(const std::string& spec, const std::string& option);

// "tv015_pv060" / "tl015_pl060" (rounded to whole degrees).
std::string angle_name(const Direction& d, char kind);

}  // namespace brt
